deltabench_module(wind
  SOURCES wind_field.cc
  PUBLIC_DEPS Eigen3::Eigen)
