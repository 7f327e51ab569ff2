deltabench_module(wind
  SOURCES
    wind_field.cc
    wind_config.cc
    turbulence_parameters.cc
    mean_wind.cc
    shaping_filter.cc
    frozen_turbulence.cc
    dryden_turbulence.cc
    von_karman_turbulence.cc
    discrete_gust.cc
    composite_wind.cc
    episode_wind.cc
    wind_factory.cc
    wind_series.cc
  PUBLIC_DEPS deltabench::common Eigen3::Eigen)

deltabench_test(wind_unit_test
  SOURCES
    test/wind_config_test.cc
    test/mean_wind_test.cc
    test/gust_test.cc
    test/shaping_filter_test.cc
    test/wind_field_test.cc
    test/wind_models_test.cc
  DEPS deltabench::wind
  LABELS unit)

deltabench_test(wind_spectral_test
  SOURCES
    test/spectral_utils.cc
    test/turbulence_validation_test.cc
  DEPS deltabench::wind
  LABELS unit)
