# emu: the puck emulator's hand as the simulator's Bullet hand (lock-step or on a physics thread
# of its own, in bus time). Kept out of hw so that a program for the real hand links no physics.
fingerbench_module(fb_emu PUBLIC_DEPS fb_hw fb_sim Threads::Threads)
