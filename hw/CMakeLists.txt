# hw: the Barrett hand over SocketCAN (Puck protocol), the real-time loop, CAN logs and the puck
# emulator's protocol side (the hand behind it is a model: a fixed one here, the simulator's in
# emu/). No physics library: tests/CMakeLists.txt checks that fb_hw's link closure has none.
fingerbench_module(fb_hw PUBLIC_DEPS fb_core fb_io Threads::Threads)
