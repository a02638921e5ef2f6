# sim: Bullet scenes of the BH8-280 (double precision), the tactile pad model, the FCL planner,
# SimHand/SimClock and the trial runner.
fingerbench_module(fb_sim PUBLIC_DEPS fb_core fb_io fb_objects PkgConfig::BULLET fcl
                   nlohmann_json::nlohmann_json)
