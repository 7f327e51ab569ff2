# One episode: set-up, event application, termination, metrics, the telemetry recorder and
# the adapters that fly a controller plug-in and a controller commanded from outside.
deltabench_module(episode
  SOURCES
    episode.cc
    event_application.cc
    external_controller.cc
    metrics.cc
    plugin_controller.cc
    telemetry_recorder.cc
    termination.cc
  PUBLIC_DEPS deltabench::scenario)

deltabench_test(episode_events_test SOURCES test/events_test.cc DEPS deltabench::episode
  LABELS closed_loop)
deltabench_test(episode_plugin_test SOURCES test/plugin_test.cc
  DEPS deltabench::episode LABELS cli)
if(DELTABENCH_BUILD_TESTS)
  target_compile_definitions(episode_plugin_test PRIVATE ${DELTABENCH_PLUGIN_DEFINITIONS})
  add_dependencies(episode_plugin_test ${DELTABENCH_TEST_PLUGINS})
endif()
deltabench_test(episode_key_ranges_test SOURCES test/key_ranges_test.cc DEPS deltabench::episode
  LABELS cli)
deltabench_test(episode_estimator_test SOURCES test/estimator_episode_test.cc
  DEPS deltabench::episode Boost::headers LABELS closed_loop)
deltabench_test(episode_external_controller_test SOURCES test/external_controller_test.cc
  DEPS deltabench::episode LABELS closed_loop)
deltabench_test(episode_encoder_rate_test SOURCES test/encoder_rate_test.cc
  DEPS deltabench::episode LABELS closed_loop)
deltabench_test(episode_solver_test SOURCES test/solver_episode_test.cc
  DEPS deltabench::episode LABELS closed_loop)
