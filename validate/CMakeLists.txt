# validate: the fidelity suite (`fingerbench validate`): named checks of the simulator against
# physics and the paper, and the report they write.
fingerbench_module(fb_validate PUBLIC_DEPS fb_bench fb_sim Threads::Threads)
