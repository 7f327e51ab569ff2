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

int RunEnvelope(const AnalysisContext& context, const EnvelopeSpec& spec,
                const std::string& out_dir, std::ostream& out) {
  RequireOneProcess();
  if (spec.x.key.key() == spec.y.key.key()) {
    throw InputError("--x and --y name the same key " + spec.x.key.key());
  }
  // the options' own checks, named by their command-line options
  try {
    ValidateEnvelopeOptions(spec.options);
  } catch (const std::invalid_argument& e) {
    // longer field names first: "max_cell_episodes" before "episodes"
    throw OptionError(e, "envelope: ",
                      {{"max_cell_episodes", "--max-cell-episodes"},
                       {"extra_episodes", "--extra-episodes"},
                       {"max_level", "--levels"},
                       {"initial", "--grid"},
                       {"episodes", "--episodes"},
                       {"p_low", "--p-low"},
                       {"p_high", "--p-high"},
                       {"budget", "--budget"},
                       {"level", "the confidence level"}});
  }

  EpisodeDesign probe;
  probe.kind = "envelope corners";
  probe.keys = {spec.x.key, spec.y.key};
  probe.values = {{spec.x.lo, spec.y.lo}, {spec.x.hi, spec.y.hi}};
  probe.seeds = {0, 0};
  AddFixedColumns(context, &probe);
  CheckDesign(context, probe, {{spec.x.lo, spec.y.hi}, {spec.x.hi, spec.y.lo}});
  const auto lock = LockAnalysisDir(out_dir, OutputKind::kEnvelope, context.options);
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
  const EnvelopeResult r =
      MapEnvelope({spec.x.lo, spec.x.hi}, {spec.y.lo, spec.y.hi}, spec.options, evaluate);

  std::string csv = "x0,x1,y0,y1,level,leaf,round,trials,failures,p,p_lo,p_hi\n";
  std::int64_t leaves = 0, undecided = 0, failing = 0;
  for (const EnvelopeCell& c : r.cells) {
    csv += FormatDouble(c.x0) + "," + FormatDouble(c.x1) + "," + FormatDouble(c.y0) + "," +
           FormatDouble(c.y1) + "," + std::to_string(c.level) + "," + (c.leaf ? "1" : "0") + "," +
           std::to_string(c.round) + "," + std::to_string(c.trials) + "," +
           std::to_string(c.failures) + "," + FormatDouble(c.p) + "," + FormatDouble(c.ci.lo) +
           "," + FormatDouble(c.ci.hi) + "\n";
    if (!c.leaf) continue;
    ++leaves;
    if (EnvelopeUndecided(c, spec.options.p_low, spec.options.p_high)) ++undecided;
    if (c.p >= 0.5) ++failing;
  }
  std::string contour = "line,x,y\n";
  const auto lines = ContourLines(r, 0.5);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    for (const auto& p : lines[l]) {
      contour += std::to_string(l) + "," + FormatDouble(p[0]) + "," + FormatDouble(p[1]) + "\n";
    }
  }
  const std::string failure =
      std::string("a failed flight") +
      (spec.fail_if ? " or " + spec.fail_if->metric + (spec.fail_if->maximize ? " > " : " < ") +
                          FormatShort(spec.fail_if->threshold)
                    : std::string());
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "%lld episodes in %d rounds; %lld cells (levels 0-%d), %lld with p >= 0.5, "
                "%lld still undecided in [%g, %g]; stop: %s",
                static_cast<long long>(r.episodes), r.rounds, static_cast<long long>(leaves),
                spec.options.max_level, static_cast<long long>(failing),
                static_cast<long long>(undecided), spec.options.p_low, spec.options.p_high,
                r.stop_reason.c_str());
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
  EnvelopeMapSpec map;
  map.title = "Failure probability: " + ControllerDisplayName(context.scenario.config) + ", " +
              context.scenario.config.episode.name;
  map.x_label = spec.x.key.label();
  map.y_label = spec.y.key.label();
  map.note = "failure: " + failure + "; " + std::to_string(r.episodes) +
             " episodes, cell centres, 50 % contour";
  WriteEnvelopeMap(r, map, out_dir + "/envelope.png");
  nlohmann::ordered_json j =
      Manifest(context.scenario.config, context.config_path, context.options.command_line);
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
  WriteFileAtomic(out_dir + "/manifest.json", j.dump(2) + "\n");
  return kExitOk;
}

}  // namespace deltabench::bench
