# io: files in and out of the core (trajectory CSV, tactile logs, thresholds files) and the strict
# YAML configuration reader with --set overrides that every module's files go through.
fingerbench_module(fb_io PUBLIC_DEPS fb_core yaml-cpp nlohmann_json::nlohmann_json)
