# Scenarios: INI files, the table of every key (one name, unit and range each), scenario
# assembly and validation, timed events, manifests, loading a controller plug-in.
deltabench_module(scenario
  SOURCES
    events.cc
    estimator_params.cc
    flight_params.cc
    ini.cc
    manifest.cc
    params.cc
    plugin_library.cc
    scenario.cc
    scenario_params.cc
    wind_params.cc
    arm_path.cc
  PUBLIC_DEPS deltabench::io deltabench::physics deltabench::control deltabench::estimator deltabench::wind
    deltabench::payloads nlohmann_json::nlohmann_json
  PRIVATE_DEPS Boost::program_options ${CMAKE_DL_LIBS})

deltabench_test(scenario_config_test SOURCES test/config_test.cc DEPS deltabench::scenario
  LABELS cli)
