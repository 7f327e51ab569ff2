deltabench_module(physics
  SOURCES
    aerial_manipulator.cc
  PUBLIC_DEPS deltabench::wind deltabench::payloads deltabench::control Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)
