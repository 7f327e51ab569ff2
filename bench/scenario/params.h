#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario/ini.h"
#include "common/number_text.h"
#include "bench/scenario/scenario_config.h"

namespace deltabench::bench {

/// The values a numeric key accepts: [lo, hi], with either end open, "(0, 1]".
struct Range {
  double lo{0.0};
  double hi{0.0};
  bool lo_open{false};
  bool hi_open{false};
  [[nodiscard]] bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "[0, 10]", "(0, 30]"
  [[nodiscard]] std::string Text() const {
    return (lo_open ? "(" : "[") + FormatDouble(lo) + ", " + FormatDouble(hi) + (hi_open ? ")" : "]");
  }
};

/// (lo, hi]: above lo, up to hi.
inline Range Above(double lo, double hi) { return {lo, hi, true, false}; }
/// (lo, hi): strictly between.
inline Range Between(double lo, double hi) { return {lo, hi, true, true}; }

/// One configurable parameter: its key ("quad.mass"), unit, help text, what values are
/// accepted, and how it reads and writes a ScenarioConfig. Every key a config file,
/// `--set`, a sweep or a randomisation can touch is one of these; there is no other way
/// into a ScenarioConfig.
struct Param {
  std::string key;
  std::string unit;      ///< "kg", "m", "rad/s", "" for dimensionless / text
  std::string help;
  std::string expected;  ///< "a number in [0.01, 100]", "one of: sphere, box"
  /// The accepted values of a number, or of each component of a vector (unset for text,
  /// choices and integers): the one place a key's range is written.
  std::optional<Range> range;
  /// Parses `value` into `config`; throws std::invalid_argument when the value is not
  /// acceptable (the table adds file, line, key and `expected` to the message).
  std::function<void(ScenarioConfig&, const std::string&)> parse;
  /// The value in `config`, formatted so that `parse` reads back the same bits.
  std::function<std::string(const ScenarioConfig&)> format;
  /// For scalar numeric parameters (sweeps, randomisation): a direct reference.
  std::function<double*(ScenarioConfig&)> scalar;
};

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
