#pragma once

// The bench's own keys (those of ScenarioConfig's own fields: episode, controller choice,
// belief, estimator type, the wind's switches) are built with common/param_spec.h's
// builders on ScenarioConfig; the modules' keys are their own lists, mounted
// (scenario_params.cc).

#include <string>

#include "bench/scenario/params.h"
#include "common/param_spec.h"

namespace deltabench::bench {

using params::FormatVec3;
using params::ParseBool;
using params::ParseVec3;
using params::SplitList;

/// The builders of common/param_spec.h for ScenarioConfig's own fields.
namespace keys {
using C = ScenarioConfig;

template <typename F>
Param Number(std::string key, F field, Range range, std::string unit, std::string help) {
  return params::Number<C>(std::move(key), field, range, std::move(unit), std::move(help));
}
template <typename F>
Param Uint64(std::string key, F field, std::string help) {
  return params::Uint64<C>(std::move(key), field, std::move(help));
}
template <typename F>
Param Boolean(std::string key, F field, std::string help) {
  return params::Boolean<C>(std::move(key), field, std::move(help));
}
template <typename T, typename F>
Param Choice(std::string key, F field, std::vector<std::pair<std::string, T>> choices,
             std::string help) {
  return params::Choice<C, T>(std::move(key), field, std::move(choices), std::move(help));
}
template <typename F>
Param Names(std::string key, F field, const std::vector<std::string>& names, std::string help) {
  return params::Names<C>(std::move(key), field, names, std::move(help));
}
template <typename T, typename F, typename N>
Param Enum(std::string key, F field, std::initializer_list<T> values, N name, std::string help) {
  return params::Enum<C, T>(std::move(key), field, values, name, std::move(help));
}
template <typename F>
Param Text(std::string key, F field, std::string help, bool allow_empty = false) {
  return params::Text<C>(std::move(key), field, std::move(help), allow_empty);
}
}  // namespace keys

/// Adds a module's entries to the table, reached from the scenario through `get`.
template <typename Inner, typename G>
void AddModuleKeys(ParamTable* t, const params::SpecList<Inner>& specs, G get) {
  for (const params::Spec<Inner>& s : specs) t->Add(params::Mount<ScenarioConfig>(s, get));
}

}  // namespace deltabench::bench
