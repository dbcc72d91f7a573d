#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "study/study.h"
#include "study/variation.h"

namespace needlelab {

/// A Monte-Carlo study (a campaign, or one shard of it): every target × task × controller
/// on N samples of the tissue and of the sensor's noise.
struct MonteCarloSpec {
  StudySpec study;                ///< Targets, tasks, controllers, jobs.
  int samples = 0;                ///< N.
  std::uint64_t seed = 1;         ///< S: sample k's streams are sampleSeed(S, k, ·).
  std::string vary = "none";      ///< Tissue variation (study/variation.h).
  std::string sensor = "ideal";   ///< Sensor spec of every run.
  std::string filter = "none";    ///< "none" or "kalman".
  double lesion_radius_mm = 5.0;  ///< A hit: the core passes within this of the target.
  double core_length_mm = 20.0;   ///< The biopsy core, centred on the final tip.
  int shard_index = 0;            ///< This shard runs the samples k with k mod count = index.
  int shard_count = 1;
  enum class KeepRuns { kFirst, kAll, kNone };
  KeepRuns runs = KeepRuns::kFirst;  ///< Step files of the first sample, all, or none.

  bool operator==(const MonteCarloSpec&) const = default;
};

/// At most this many runs in one process (a campaign or one of its shards: samples per shard ×
/// targets × tasks × controllers). At about 150 runs/s on two cores that is ~18 hours and
/// ~2 GB of rows; larger campaigns are split with --shard K/N (and merged).
inline constexpr std::int64_t kMaxRunsPerShard = 10'000'000;

/// One sample run's outcome (a row of samples.csv).
struct SampleRow {
  int sample = 0;
  int target = 0;
  Task task = Task::kPathFollowing;
  std::string controller;
  bool success = false;           ///< The controller stopped at the goal (as it saw the tip).
  int steps = 0;
  double final_err_mm = 0.0;      ///< True tip to target, ‖(x, y) − goal‖.
  double lateral_err_mm = 0.0;    ///< True tip y − target y.
  double pass_distance_mm = 0.0;  ///< Target to the biopsy core.
  bool hit = false;               ///< pass_distance ≤ lesion radius.
  double p_base = 0.0, p_template = 0.0;
  double min_stretch = 1.0;
  StopReason stop = StopReason::kRunning;
  std::vector<double> params;     ///< The sample's tissue parameters (MonteCarloResult order).

  bool operator==(const SampleRow&) const = default;
};

/// A campaign's results: the rows in a fixed order (targets by depth, then task, then
/// controller, then sample) and the kept runs.
struct MonteCarloResult {
  std::vector<std::string> param_names;
  std::vector<SampleRow> rows;
  std::vector<TargetPlan> plans;  ///< The nominal plan of every target, in row order.
  std::vector<RunResult> runs;    ///< Kept runs, with `sample` in their stem.
  std::vector<int> run_samples;   ///< The sample of each kept run.
};

/// Per target × task × controller, over its samples.
struct SampleSummary {
  int target = 0;
  double depth_mm = 0.0;
  Task task = Task::kPathFollowing;
  std::string controller;
  int n = 0;
  double success_rate = 0.0, hit_rate = 0.0;
  double pass_distance_p50_mm = 0.0, pass_distance_p95_mm = 0.0, final_err_p95_mm = 0.0;
  double p_base_p50 = 0.0, p_base_p95 = 0.0, p_template_p50 = 0.0, p_template_p95 = 0.0;
  double min_stretch_p05 = 1.0;
};

/// The distance from the target (x_goal, y_goal) to the biopsy core: the segment of length
/// `core_length_mm` centred on the final tip along the final tip's direction (1, k)/√(1 + k²).
[[nodiscard]] double passDistanceMm(const TipState& final_tip, double x_goal_mm, double y_goal_mm,
                                    double core_length_mm);

/// The q-quantile (0 ≤ q ≤ 1) by linear interpolation between order statistics (the usual
/// "type 7" definition); NaN for no values.
[[nodiscard]] double quantile(std::vector<double> values, double q);

/// Checks the spec against the phantom (study spec, sample count, shard, variation,
/// sensor, filter, radii); throws std::invalid_argument naming the option ("--shard: 3/2 …").
void validateMonteCarloSpec(const Phantom& phantom, const MonteCarloSpec& spec);

/// Runs this shard of the campaign on spec.study.jobs threads. Rows are identical whatever
/// the number of jobs or the shard split. `progress(done, total)` from worker threads.
[[nodiscard]] MonteCarloResult runMonteCarlo(const Phantom& phantom, const MonteCarloSpec& spec,
                                             const std::function<void(int, int)>& progress = {},
                                             const std::atomic<bool>* cancel = nullptr);

/// The summary rows of a result, in row order.
[[nodiscard]] std::vector<SampleSummary> summarizeSamples(const MonteCarloResult& result);

}  // namespace needlelab
