// Keys of the [wind] section: the wind's own lists (mean wind and shear, turbulence, gusts),
// and the bench's two switches: whether there is turbulence (wind.turbulence = none) and
// which spectrum (wind.turbulence_model).

#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario_params.h"

namespace deltabench::bench {
namespace {

// the wind's turbulence level, or "none" (the scenario's turbulence_on)
Param TurbulenceLevelParam() {
  Param p = params::Mount<ScenarioConfig>(wind::TurbulenceIntensitySpec(),
                                          [](auto& c) -> auto& { return c.wind.turbulence; });
  p.expected.replace(0, std::string("one of: ").size(), "one of: none, ");
  auto level = p.parse;
  p.parse = [level](ScenarioConfig& c, const std::string& s) {
    if (s == "none") {
      c.turbulence_on = false;
      return;
    }
    level(c, s);
    c.turbulence_on = true;
  };
  auto format = p.format;
  p.format = [format](const ScenarioConfig& c) {
    return c.turbulence_on ? format(c) : std::string("none");
  };
  p.offset = -1;  // fills turbulence_on too
  return p;
}

}  // namespace

void RegisterWindParams(ParamTable* t) {
  AddModuleKeys(t, wind::MeanWindSpecs(), [](auto& c) -> auto& { return c.wind.mean; });
  t->Add(TurbulenceLevelParam());
  t->Add(keys::Enum<wind::TurbulenceModel>(
      "wind.turbulence_model", [](auto& c) -> auto& { return c.turbulence_model; },
      {wind::TurbulenceModel::kDryden, wind::TurbulenceModel::kVonKarman},
      [](wind::TurbulenceModel m) { return wind::ToString(m); }, "turbulence spectrum"));
  AddModuleKeys(t, wind::TurbulenceSpecs(), [](auto& c) -> auto& { return c.wind.turbulence; });
  AddModuleKeys(t, wind::GustSpecs(), [](auto& c) -> auto& { return c.wind.gusts; });
}

}  // namespace deltabench::bench
