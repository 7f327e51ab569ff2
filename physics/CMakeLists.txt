deltabench_module(physics
  SOURCES
    aerial_manipulator.cc
    constraint_solver.cc
    aero_drag.cc
    config_validation.cc
    vehicle_config.cc
    rotor_model.cc
    sensors.cc
    servo_actuator.cc
    servo_bus.cc
    servo_profile.cc
    trim.cc
  PUBLIC_DEPS deltabench::common deltabench::wind deltabench::payloads deltabench::messages deltabench::kinematics Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)

deltabench_test(physics_sensors_test SOURCES test/sensors_test.cc DEPS deltabench::physics LABELS unit)

deltabench_test(physics_truth_test
  SOURCES test/physics_truth_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_servo_test
  SOURCES test/physics_servo_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_model_test
  SOURCES test/physics_model_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_payload_events_test
  SOURCES test/payload_events_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_payload_cable_test
  SOURCES test/payload_cable_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_trim_test
  SOURCES test/trim_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_arm_calibration_test
  SOURCES test/arm_calibration_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_linkage_models_test
  SOURCES test/linkage_models_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_servo_actuator_test
  SOURCES test/servo_actuator_test.cc
  DEPS deltabench::physics
  LABELS physics)
deltabench_test(physics_constraint_solver_test
  SOURCES test/constraint_solver_test.cc
  DEPS deltabench::physics
  LABELS physics)
