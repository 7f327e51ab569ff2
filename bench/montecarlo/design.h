#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/montecarlo/randomize.h"
#include "bench/scenario/scenario_config.h"

/// Experiment designs: batches whose episodes fly given points instead of random draws
/// (the sensitivity, envelope and falsification analyses, bench/studies/).
///
/// A design is a table: one row per episode with a value of each of its keys and the
/// episode's seed. A cell of a batch with a design (BatchCell::design) flies row `index` as
/// episode `index`: its keys set to the row's values, its seed the row's seed (the wind,
/// sensor noise and the cell's remaining `[randomize]` draws follow from it), so that two
/// rows with the same seed meet the same wind. Everything else is the batch engine's:
/// workers, time limits, crash isolation, resume, shards, MPI ranks, the same bytes
/// whatever the number of workers.
namespace deltabench::bench {

/// One column of a design: a numeric key `--randomize` takes (a scenario key or a
/// component of a vector key), or a parameter of a structured disturbance flown as a timed
/// event (bench/scenario/events.h):
///   gust.amplitude   m/s, >= 0   a 1 - cosine gust (wind.gust) of this peak speed ...
///   gust.direction   deg         ... blowing toward this direction (wind.direction's
///                                convention: counter-clockwise from east) ...
///   gust.elevation   deg, [-90, 90]  ... tilted up from the horizontal by this angle ...
///   gust.time        s, >= 0     ... starting at this time ...
///   gust.rise        s, > 0      ... reaching its peak after this rise (and falling as long)
///   gust.hold        s, >= 0     ... holding its peak this long in between
///   release.time     s, >= 0     the payload released at this time (belief kept: the
///                                controller is not told)
///   dropout.time     s, >= 0     the motion capture lost at this time ...
///   dropout.duration s, > 0      ... for this long
/// A disturbance whose keys are not all in the design takes the defaults of the others
/// (gust: 3 m/s toward 0 deg, elevation 0, at 2 s, rise 1 s, hold 0; dropout: at 2 s for
/// 0.5 s), so that one key is enough to add it.
class DesignKey {
 public:
  /// Resolves `key`. Throws InputError "ORIGIN: unknown key 'K' (...)" for a key that is
  /// neither a disturbance parameter nor a numeric key, naming what is accepted.
  static DesignKey Resolve(const std::string& key, const std::string& origin);

  [[nodiscard]] const std::string& key() const { return key_; }
  /// True for a disturbance parameter (flown as an event), false for a scenario key.
  [[nodiscard]] bool disturbance() const { return ref_.key().empty(); }
  /// Its unit ("kg", "m/s", "deg"; "" when dimensionless).
  [[nodiscard]] std::string unit() const;
  /// "payload.mass [kg]": the key with its unit, for axis labels.
  [[nodiscard]] std::string label() const;
  /// What the key accepts, with its unit (for error messages).
  [[nodiscard]] std::string expected() const;
  /// Checks that `value` is accepted by the key on top of `config` (the scenario key's own
  /// range check; a disturbance parameter's range). Throws std::invalid_argument.
  void Check(const ScenarioConfig& config, double value) const;

  /// The scenario key (disturbance(): none).
  [[nodiscard]] const ParamRef& ref() const { return ref_; }

  /// The disturbance parameters, in the order above.
  static const std::vector<std::string>& DisturbanceKeys();

 private:
  ParamRef ref_;     // scenario keys
  std::string key_;  // canonical
};

/// The design of a batch cell.
struct EpisodeDesign {
  std::string kind;                         ///< what made it ("sensitivity: saltelli"), manifest
  std::vector<DesignKey> keys;              ///< its columns
  std::vector<std::vector<double>> values;  ///< [episode][key]
  std::vector<std::uint64_t> seeds;         ///< [episode]

  [[nodiscard]] std::int64_t size() const { return static_cast<std::int64_t>(seeds.size()); }
  /// The keys' names, in column order.
  [[nodiscard]] std::vector<std::string> names() const;
  /// A hash of the kind, keys, values (bit patterns) and seeds (the batch's identity).
  [[nodiscard]] std::uint64_t Hash() const;
  /// Sets row `index`'s values into `config` (scenario keys through their own parse, the
  /// disturbances as events appended to config->events) and returns them as text (the
  /// episodes.csv columns). Throws std::invalid_argument when a key rejects its value.
  std::vector<std::string> Apply(ScenarioConfig* config, std::int64_t index) const;
  /// Throws std::logic_error unless every row has one value per key and a seed.
  void Validate() const;
};

/// The timed events that the disturbance values `values` (key -> value, any subset of
/// DesignKey::DisturbanceKeys) make: "T wind.gust amplitude=x,y,z rise=R hold=H",
/// "T payload.release", "T mocap.dropout duration=D" (what Apply appends; falsify writes
/// them as the worst case's event script).
std::vector<std::string> DisturbanceEvents(
    const std::vector<std::pair<std::string, double>>& values);

}  // namespace deltabench::bench
