deltabench_module(payloads
  SOURCES payload.cc
  PUBLIC_DEPS deltabench::common Eigen3::Eigen)

deltabench_test(payloads_test SOURCES test/payload_test.cc DEPS deltabench::payloads)
