# core: the algorithm, policies, tactile data, thresholds, the Hand seam, the task loop and the
# kinematics. Standard library and Eigen only: no Bullet, no CAN, no file or console I/O.
fingerbench_module(fb_core PUBLIC_DEPS Eigen3::Eigen)
