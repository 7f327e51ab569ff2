# What every module shares: the counter-based random streams (random_stream.h), numbers as
# text (number_text.h), parameters declared by the module that owns them (param_spec.h),
# enum names (enum_names.h) and constants. Depends on the standard library and Eigen.
deltabench_module(common
  SOURCES
    number_text.cc
  PUBLIC_DEPS Eigen3::Eigen)

deltabench_test(common_test SOURCES test/utf8_test.cc DEPS deltabench::common)
