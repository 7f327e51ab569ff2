#include "bench/studies/envelope_run.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/plugin_library.h"
#include "bench/studies/sweep.h"
#include "common/number_text.h"

namespace deltabench::bench {

namespace {

// Checks `spec` (InputError for bad input, nothing written): its options and its four
// corners against the scenario.
void CheckEnvelope(const AnalysisContext& context, const EnvelopeSpec& spec) {
  RequireOneProcess();
  if (spec.x.key.key() == spec.y.key.key()) {
    throw InputError(spec.x.option + " and " + spec.y.option + " name the same key " +
                     spec.x.key.key());
  }
  try {
    ValidateEnvelopeOptions(spec.options);
  } catch (const std::invalid_argument& e) {
    throw OptionError(e, "envelope: ");
  }
  EpisodeDesign probe;
  probe.kind = "envelope corners";
  probe.keys = {spec.x.key, spec.y.key};
  probe.values = {{spec.x.lo, spec.y.lo}, {spec.x.hi, spec.y.hi}};
  probe.seeds = {0, 0};
  AddFixedColumns(context, &probe);
  CheckDesign(context, probe, {{spec.x.lo, spec.y.hi}, {spec.x.hi, spec.y.lo}});
}

// The map: each round's queries flown as one design batch (OUT/rounds/NN), episode k of
// every cell with the seed EpisodeSeed(master seed, k).
EnvelopeResult MapEnvelopeRounds(const AnalysisContext& context, const EnvelopeSpec& spec,
                                 const std::string& out_dir) {
  const auto evaluate = [&](const std::vector<EnvelopeQuery>& queries, int round) {
    auto design = std::make_shared<EpisodeDesign>();
    design->kind = "envelope round " + std::to_string(round);
    design->keys = {spec.x.key, spec.y.key};
    for (const EnvelopeQuery& q : queries) {
      design->values.push_back({q.x, q.y});
      design->seeds.push_back(
          EpisodeSeed(context.options.seed, static_cast<std::uint64_t>(q.episode)));
    }
    AddFixedColumns(context, design.get());
    const DesignBatch batch = RunDesign(context, design, RoundDir(out_dir, round, 2), false);
    RequireComplete(batch);
    // a flight that did not end well, or (--fail-if) a metric past its threshold
    const std::vector<double> v =
        spec.fail_if ? batch.table.OkValues(spec.fail_if->metric) : std::vector<double>();
    std::vector<bool> failed;
    for (std::size_t i = 0; i < batch.table.status.size(); ++i) {
      const bool beyond = spec.fail_if && (spec.fail_if->maximize ? v[i] > spec.fail_if->threshold
                                                                  : v[i] < spec.fail_if->threshold);
      failed.push_back(batch.table.status[i] != "ok" || beyond);
    }
    return failed;
  };
  return MapEnvelope({spec.x.lo, spec.x.hi}, {spec.y.lo, spec.y.hi}, spec.options, evaluate);
}

// the leaves of the map counted: all, still undecided, with p >= 0.5
struct LeafCounts {
  std::int64_t leaves{0};
  std::int64_t undecided{0};
  std::int64_t failing{0};
};

// OUT/envelope.csv: every cell; *counts: its leaves
std::string EnvelopeCsv(const EnvelopeResult& r, const EnvelopeOptions& o, LeafCounts* counts) {
  std::string csv = "x0,x1,y0,y1,level,leaf,round,trials,failures,p,p_lo,p_hi\n";
  for (const EnvelopeCell& c : r.cells) {
    csv += FormatDouble(c.x0) + "," + FormatDouble(c.x1) + "," + FormatDouble(c.y0) + "," +
           FormatDouble(c.y1) + "," + std::to_string(c.level) + "," + (c.leaf ? "1" : "0") + "," +
           std::to_string(c.round) + "," + std::to_string(c.trials) + "," +
           std::to_string(c.failures) + "," + FormatDouble(c.p) + "," + FormatDouble(c.ci.lo) +
           "," + FormatDouble(c.ci.hi) + "\n";
    if (!c.leaf) continue;
    ++counts->leaves;
    if (EnvelopeUndecided(c, o.p_low, o.p_high)) ++counts->undecided;
    if (c.p >= 0.5) ++counts->failing;
  }
  return csv;
}

// OUT/contour.csv: the 50 % iso-line's points, one polyline after the other
std::string ContourCsv(const EnvelopeResult& r) {
  std::string contour = "line,x,y\n";
  const auto lines = ContourLines(r, 0.5);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    for (const auto& p : lines[l]) {
      contour += std::to_string(l) + "," + FormatDouble(p[0]) + "," + FormatDouble(p[1]) + "\n";
    }
  }
  return contour;
}

// what counts as a failure: "a failed flight" or "a failed flight or METRIC > VALUE"
std::string FailureText(const EnvelopeSpec& spec) {
  return std::string("a failed flight") +
         (spec.fail_if ? " or " + spec.fail_if->metric + (spec.fail_if->maximize ? " > " : " < ") +
                             FormatShort(spec.fail_if->threshold)
                       : std::string());
}

// the summary line of envelope.md and of what `envelope` prints
std::string EnvelopeSummary(const EnvelopeResult& r, const EnvelopeOptions& o,
                            const LeafCounts& counts) {
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "%lld episodes in %d rounds; %lld cells (levels 0-%d), %lld with p >= 0.5, "
                "%lld still undecided in [%g, %g]; stop: %s",
                static_cast<long long>(r.episodes), r.rounds, static_cast<long long>(counts.leaves),
                o.max_level, static_cast<long long>(counts.failing),
                static_cast<long long>(counts.undecided), o.p_low, o.p_high, r.stop_reason.c_str());
  return summary;
}

// OUT/envelope.png: the map with its 50 % contour
void WriteEnvelopePng(const AnalysisContext& context, const EnvelopeSpec& spec,
                      const EnvelopeResult& r, const std::string& failure,
                      const std::string& path) {
  EnvelopeMapSpec map;
  map.title = "Failure probability: " + ControllerDisplayName(context.scenario.config) + ", " +
              context.scenario.config.episode.name;
  map.x_label = spec.x.key.label();
  map.y_label = spec.y.key.label();
  map.note = "failure: " + failure + "; " + std::to_string(r.episodes) +
             " episodes, cell centres, 50 % contour";
  WriteEnvelopeMap(r, map, path);
}

// OUT/manifest.json: the scenario's manifest and the map's settings and ending
nlohmann::ordered_json EnvelopeManifest(const AnalysisContext& context, const EnvelopeSpec& spec,
                                        const EnvelopeResult& r, const std::string& failure) {
  nlohmann::ordered_json j =
      Manifest(context.scenario.config, context.config_path, context.options.command_line,
               "envelope");
  nlohmann::ordered_json e;
  e["x"] = {{"key", spec.x.key.key()}, {"lo", spec.x.lo}, {"hi", spec.x.hi}};
  e["y"] = {{"key", spec.y.key.key()}, {"lo", spec.y.lo}, {"hi", spec.y.hi}};
  e["failure"] = failure;
  e["initial"] = spec.options.initial;
  e["max_level"] = spec.options.max_level;
  e["episodes_per_cell"] = spec.options.episodes;
  e["extra_episodes"] = spec.options.extra_episodes;
  e["max_cell_episodes"] = spec.options.max_cell_episodes;
  e["p_low"] = spec.options.p_low;
  e["p_high"] = spec.options.p_high;
  e["budget"] = spec.options.budget;
  e["master_seed"] = context.options.seed;
  e["episodes"] = r.episodes;
  e["rounds"] = r.rounds;
  e["stop"] = r.stop_reason;
  j["envelope"] = e;
  j["complete"] = true;  // written last: the analysis is whole
  return j;
}

}  // namespace

int RunEnvelope(const AnalysisContext& context, const EnvelopeSpec& spec,
                const std::string& out_dir, std::ostream& out) {
  CheckEnvelope(context, spec);
  const auto lock = LockAnalysisDir(out_dir, OutputKind::kEnvelope, context.options);
  const EnvelopeResult r = MapEnvelopeRounds(context, spec, out_dir);

  LeafCounts counts;
  const std::string csv = EnvelopeCsv(r, spec.options, &counts);
  const std::string contour = ContourCsv(r);
  const std::string failure = FailureText(spec);
  const std::string summary = EnvelopeSummary(r, spec.options, counts);
  const std::string md = "# Failure envelope\n\nfailure: " + failure + "\n\nx: " + spec.x.origin +
                         "\ny: " + spec.y.origin + "\n\n" + summary +
                         "\n\nCells: envelope.csv (Wilson " +
                         FormatShort(spec.options.level * 100) +
                         " % intervals); 50 % contour: contour.csv; map: envelope.png.\n";
  out << "failure envelope (" << failure << ")\n  x " << spec.x.origin << "\n  y " << spec.y.origin
      << "\n  " << summary << "\n";
  WriteFileAtomic(out_dir + "/envelope.csv", csv);
  WriteFileAtomic(out_dir + "/contour.csv", contour);
  WriteFileAtomic(out_dir + "/envelope.md", md);
  WriteEnvelopePng(context, spec, r, failure, out_dir + "/envelope.png");
  WriteFileAtomic(out_dir + "/manifest.json",
                  EnvelopeManifest(context, spec, r, failure).dump(2) + "\n");
  return kExitOk;
}

}  // namespace deltabench::bench
