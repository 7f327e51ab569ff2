deltabench_module(control
  SOURCES
    delta_kinematics.cc
  PUBLIC_DEPS Eigen3::Eigen)

deltabench_test(control_kinematics_test
  SOURCES test/delta_kinematics_test.cc
  DEPS deltabench::control)
