deltabench_module(control
  SOURCES
    trajectory.cc
    butterworth.cc
    ndob.cc
    eso.cc
    effector_estimator.cc
    flatness.cc
    arm_controller.cc
    attitude_control.cc
    reference_controller.cc
    controller_factory.cc
    controller_params.cc
    inner_loop.cc
    mixer.cc
    hover_thrust_estimator.cc
    px4_controller.cc
    rate_controller.cc
  PUBLIC_DEPS deltabench::common deltabench::messages deltabench::kinematics Eigen3::Eigen)

deltabench_test(control_trajectory_test
  SOURCES test/trajectory_test.cc
  DEPS deltabench::control)

deltabench_test(control_mixer_test
  SOURCES test/mixer_test.cc
  DEPS deltabench::control)

deltabench_test(control_rate_controller_test
  SOURCES test/rate_controller_test.cc
  DEPS deltabench::control)

deltabench_test(control_px4_controller_test
  SOURCES test/px4_controller_test.cc
  DEPS deltabench::control)

deltabench_test(control_arm_controller_test
  SOURCES test/arm_controller_test.cc
  DEPS deltabench::control)

deltabench_test(control_butterworth_test
  SOURCES test/butterworth_test.cc
  DEPS deltabench::control)

deltabench_test(control_ndob_test
  SOURCES test/ndob_test.cc
  DEPS deltabench::control)

deltabench_test(control_eso_test
  SOURCES test/eso_test.cc
  DEPS deltabench::control)

deltabench_test(control_effector_estimator_test
  SOURCES test/effector_estimator_test.cc
  DEPS deltabench::control)

deltabench_test(control_flatness_test
  SOURCES test/flatness_test.cc
  DEPS deltabench::control)

deltabench_test(control_reference_controller_test
  SOURCES test/reference_controller_test.cc
  DEPS deltabench::control)

deltabench_test(control_controller_trim_test
  SOURCES test/controller_trim_test.cc
  DEPS deltabench::control)

deltabench_test(control_hover_thrust_estimator_test
  SOURCES test/hover_thrust_estimator_test.cc
  DEPS deltabench::control)
