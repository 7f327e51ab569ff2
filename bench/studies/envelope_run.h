#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "bench/studies/design_run.h"
#include "bench/studies/envelope.h"

/// `deltabench envelope`: where a controller fails over two factors.
///
/// The probability that an episode fails — its flight ends early (flipped, ground contact,
/// a bound, a servo singularity, ...) or, with a criterion, a metric passes a threshold —
/// estimated per cell of the plane of two factors, with its Wilson interval, refined where
/// the probability is undecided between p_low and p_high or where the 50 % boundary passes
/// between neighbours (bench/studies/envelope.h). The episodes of a cell fly at its
/// centre; episode k of every cell flies the seed EpisodeSeed(master seed, k), so that
/// neighbouring cells meet the same winds (common random numbers) and the map is smooth
/// where the failure depends on the factors only. Each round is one design batch,
/// DIR/rounds/NN (workers, --resume: a command run again replays the finished rounds from
/// their tables and goes on).
namespace deltabench::bench {

struct EnvelopeSpec {
  BoundedKey x;
  BoundedKey y;
  std::optional<MetricGoal> fail_if;  ///< a metric criterion besides a failed flight
  EnvelopeOptions options;
};

/// Maps the envelope into `out_dir`: rounds/NN/ (the batches), envelope.csv (every cell:
/// bounds, level, leaf, round, trials, failures, p, Wilson interval), contour.csv (the 50 %
/// iso-line's points, one polyline after the other), envelope.md, envelope.png and
/// manifest.json; prints a summary to `out`. Returns the exit code. Throws InputError for
/// bad input before anything is written, std::runtime_error when episodes were lost.
int RunEnvelope(const AnalysisContext& context, const EnvelopeSpec& spec,
                const std::string& out_dir, std::ostream& out);

}  // namespace deltabench::bench
