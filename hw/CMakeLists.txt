# hw: the Barrett hand over SocketCAN (Puck protocol), the real-time loop, CAN logs and the puck
# emulator driven by the simulator.
fingerbench_module(fb_hw PUBLIC_DEPS fb_core fb_io fb_sim Threads::Threads)
