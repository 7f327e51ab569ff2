deltabench_module(estimator
  SOURCES
    estimator_config.cc
    nav_state.cc
    imu_history.cc
    error_covariance.cc
    ekf_estimator.cc
    complementary_estimator.cc
    raw_estimator.cc
    estimator_factory.cc
  PUBLIC_DEPS Eigen3::Eigen)
