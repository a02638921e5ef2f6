# objects: the object catalogue as data (data/*.yaml) and its validating loader.
fingerbench_module(fb_objects PUBLIC_DEPS fb_core fb_io Eigen3::Eigen)
