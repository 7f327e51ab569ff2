#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario/ini.h"
#include "common/number_text.h"
#include "common/param_spec.h"
#include "bench/scenario/scenario_config.h"

namespace deltabench::bench {

using params::Above;
using params::Between;
using params::Range;

/// One configurable parameter of a scenario: its key ("quad.mass"), unit, help text, what
/// values are accepted, and how it reads and writes a ScenarioConfig. Every key a config
/// file, `--set`, a sweep or a randomisation can touch is one of these; there is no other
/// way into a ScenarioConfig. Most are a module's own entries (declared beside the struct
/// they fill, common/param_spec.h) mounted where the scenario holds that struct.
using Param = params::Spec<ScenarioConfig>;

/// The table of every parameter of a scenario.
class ParamTable {
 public:
  /// The scenario table (built once, immutable).
  static const ParamTable& Scenario();

  /// Applies one entry; throws InputError "ORIGIN: key 'K' value 'V': expected ..." for
  /// an unknown key (with close matches suggested) or a bad value.
  void Apply(ScenarioConfig& config, const IniEntry& entry) const;

  [[nodiscard]] const Param* Find(const std::string& key) const;
  [[nodiscard]] const std::vector<Param>& params() const { return params_; }

  /// Every key with its current value, in table order (for the manifest and `--help`).
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> Dump(
      const ScenarioConfig& config) const;

  void Add(Param param);

  /// Registers `alias` as a second name of `key` ("controller" for "controller.name"):
  /// the name batch keys may be given by (sweeps, randomisation, `--set` of a batch) and
  /// the short name the key is shown under.
  void AddAlias(std::string alias, std::string key);
  /// The key `name` stands for: the key of an alias, else `name` itself.
  [[nodiscard]] std::string ResolveAlias(const std::string& name) const;
  /// The name `key` is shown under: its alias where it has one, else `key` itself.
  [[nodiscard]] std::string ShortName(const std::string& key) const;

 private:
  std::vector<Param> params_;
  std::vector<std::pair<std::string, std::string>> aliases_;  ///< (alias, key)
};

}  // namespace deltabench::bench
