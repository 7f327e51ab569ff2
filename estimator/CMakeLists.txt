deltabench_module(estimator
  SOURCES
    estimator_config.cc
    estimator_support.cc
    nav_state.cc
    imu_history.cc
    error_covariance.cc
    ekf_estimator.cc
    complementary_estimator.cc
    raw_estimator.cc
    estimator_factory.cc
  PUBLIC_DEPS deltabench::common deltabench::messages Eigen3::Eigen)

# synthetic truth and sensors (Eigen and the random stream only), for the tests and perf
if(DELTABENCH_BUILD_TESTS OR DELTABENCH_BUILD_BENCHMARKS)
  add_library(deltabench_estimator_sim STATIC test/truth_trajectory.cc test/sensor_simulator.cc)
  target_link_libraries(deltabench_estimator_sim
    PUBLIC deltabench::estimator deltabench::common PRIVATE deltabench::options)
endif()

deltabench_test(estimator_test
  SOURCES
    test/truth_trajectory_test.cc
    test/estimator_config_test.cc
    test/ekf_estimator_test.cc
    test/complementary_estimator_test.cc
    test/raw_estimator_test.cc
  DEPS deltabench::estimator deltabench_estimator_sim
  LABELS unit)

if(DELTABENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(estimator_perf perf/estimator_perf.cc)
  target_link_libraries(estimator_perf
    PRIVATE deltabench::estimator deltabench_estimator_sim deltabench::options
      benchmark::benchmark)
endif()
