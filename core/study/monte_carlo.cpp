#include "study/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "control/registry.h"
#include "control/tip_filter.h"
#include "study/parallel.h"

namespace needlelab {

double passDistanceMm(const TipState& tip, double x_goal_mm, double y_goal_mm, double core_length_mm) {
  // Nearest point of the segment c + t·d, |t| ≤ ℓ/2, to the target p.
  const Eigen::Vector2d c(tip[0], tip[1]);
  const Eigen::Vector2d d = Eigen::Vector2d(1.0, tip[2]).normalized();
  const Eigen::Vector2d p(x_goal_mm, y_goal_mm);
  const double half = core_length_mm / 2.0;
  const double t = std::clamp((p - c).dot(d), -half, half);
  return (p - (c + t * d)).norm();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void validateMonteCarloSpec(const Phantom& phantom, const MonteCarloSpec& spec) {
  validateStudySpec(phantom, spec.study);
  if (spec.samples < 1) throw std::invalid_argument("--samples: must be at least 1");
  if (spec.shard_count < 1 || spec.shard_index < 0 || spec.shard_index >= spec.shard_count) {
    throw std::invalid_argument("--shard: " + std::to_string(spec.shard_index) + "/" +
                                std::to_string(spec.shard_count) +
                                " is not a shard (K/N with 0 <= K < N)");
  }
  try {
    (void)parseVariation(spec.vary, phantom.scene);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--vary: ") + e.what());
  }
  if (const std::string err = validateSensorSpec(spec.sensor); !err.empty()) {
    throw std::invalid_argument("--sensor: " + err);
  }
  if (!tipFilterKind(spec.filter)) {
    throw std::invalid_argument("--filter: unknown filter '" + spec.filter + "' (accepted: none, kalman)");
  }
  if (!(spec.lesion_radius_mm > 0.0) || !std::isfinite(spec.lesion_radius_mm)) {
    throw std::invalid_argument("--lesion-radius: must be a finite number > 0 mm");
  }
  if (!(spec.core_length_mm >= 0.0) || !std::isfinite(spec.core_length_mm)) {
    throw std::invalid_argument("--core-length: must be a finite number >= 0 mm");
  }
  // Bounded work: the runs of this process, counted without overflow.
  const std::int64_t shard_samples =
      (static_cast<std::int64_t>(spec.samples) - spec.shard_index + spec.shard_count - 1) / spec.shard_count;
  const std::int64_t runs = shard_samples * static_cast<std::int64_t>(studyTargets(phantom, spec.study).size()) *
                            static_cast<std::int64_t>(spec.study.tasks.size()) *
                            static_cast<std::int64_t>(spec.study.controllers.size());
  if (runs > kMaxRunsPerShard) {
    throw std::invalid_argument("--samples: " + std::to_string(runs) + " runs in one process (" +
                                std::to_string(shard_samples) + " samples × targets × tasks × controllers), more than "
                                "the limit of " + std::to_string(kMaxRunsPerShard) +
                                ": split the campaign with --shard K/N");
  }
}

MonteCarloResult runMonteCarlo(const Phantom& phantom, const MonteCarloSpec& spec,
                               const std::function<void(int, int)>& progress,
                               const std::atomic<bool>* cancel) {
  validateMonteCarloSpec(phantom, spec);
  const Scene& nominal = phantom.scene;
  const NeedleModel nominal_model(nominal);
  const VariationSpec vary = parseVariation(spec.vary, nominal);
  const std::vector<Target> targets = studyTargets(phantom, spec.study);
  // This shard's samples.
  std::vector<int> samples;
  for (std::int64_t k = spec.shard_index; k < spec.samples; k += spec.shard_count) {
    samples.push_back(static_cast<int>(k));  // k < samples: an int (the sum may not be)
  }
  const int n_targets = static_cast<int>(targets.size());
  const int n_tasks = static_cast<int>(spec.study.tasks.size());
  const int n_ctrl = static_cast<int>(spec.study.controllers.size());
  const int n_samples = static_cast<int>(samples.size());
  const int n_runs = n_targets * n_tasks * n_ctrl * n_samples;
  const int total = n_targets + n_samples + n_runs;
  std::atomic<int> done{0};
  auto tick = [&] {
    const int d = ++done;
    if (progress) progress(d, total);
  };

  MonteCarloResult out;
  out.param_names = variationParameterNames(vary, nominal);

  // The nominal plans (the planner does not know the sample), then every sample's tissue.
  out.plans.resize(n_targets);
  std::string error = parallelFor(
      n_targets, spec.study.jobs,
      [&](int t) {
        out.plans[t] = planTarget(nominal_model, targets[t], 1.0, phantom.planning.entry);
      },
      cancel, tick);
  if (!error.empty()) throw std::runtime_error(error);
  std::vector<std::unique_ptr<NeedleModel>> plants(n_samples);
  std::vector<std::vector<double>> params(n_samples);
  error = parallelFor(
      n_samples, spec.study.jobs,
      [&](int i) {
        Rng rng(sampleSeed(spec.seed, static_cast<std::uint64_t>(samples[i]), SampleStream::kTissue));
        plants[i] = std::make_unique<NeedleModel>(sampleScene(nominal, vary, rng, &params[i]));
      },
      cancel, tick);
  if (!error.empty()) throw std::runtime_error(error);

  // Every target × task × controller × sample, each into its own slot.
  std::vector<ControllerSettings> settings(n_ctrl);
  for (int c = 0; c < n_ctrl; ++c) {
    settings[c] = studyControllerSettings(spec.study, spec.study.controllers[c]);
    settings[c].sensor = spec.sensor;
    settings[c].filter = spec.filter;
  }
  std::vector<SampleRow> rows(n_runs);
  std::vector<std::unique_ptr<RunResult>> kept(n_runs);
  std::vector<char> finished(n_runs, 0);
  error = parallelFor(
      n_runs, spec.study.jobs,
      [&](int k) {
        const int i = k % n_samples;
        const int c = (k / n_samples) % n_ctrl;
        const int task = (k / (n_samples * n_ctrl)) % n_tasks;
        const int t = k / (n_samples * n_ctrl * n_tasks);
        ControllerSettings s = settings[c];
        s.seed = sampleSeed(spec.seed, static_cast<std::uint64_t>(samples[i]), SampleStream::kSensor);
        ControlRun run(*plants[i], out.plans[t], spec.study.tasks[task], s, &nominal);
        run.runToEnd();
        const TargetPlan& plan = out.plans[t];
        SampleRow& row = rows[k];
        row.sample = samples[i];
        row.target = plan.target.id;
        row.task = spec.study.tasks[task];
        row.controller = spec.study.controllers[c];
        row.stop = run.stopReason();
        row.success = row.stop == StopReason::kGoalReached;
        row.steps = static_cast<int>(run.history().size());
        const TipState tip = run.history().empty() ? run.plant().tip() : run.history().back().y_after;
        const TipState goal = run.goal();  // the target where its tissue has moved it
        row.final_err_mm = std::hypot(tip[0] - goal[0], tip[1] - goal[1]);
        row.lateral_err_mm = tip[1] - goal[1];
        row.pass_distance_mm = passDistanceMm(tip, goal[0], goal[1], spec.core_length_mm);
        row.hit = row.pass_distance_mm <= spec.lesion_radius_mm;
        const Effort e = run.effort();
        row.p_base = e.p_base;
        row.p_template = e.p_template;
        for (const StepRecord& r : run.history()) row.min_stretch = std::min(row.min_stretch, r.min_stretch);
        row.params = params[i];
        const bool keep = spec.runs == MonteCarloSpec::KeepRuns::kAll ||
                          (spec.runs == MonteCarloSpec::KeepRuns::kFirst && samples[i] == 0);
        if (keep) kept[k] = std::make_unique<RunResult>(runResultOf(run, row.controller));
        finished[k] = 1;
      },
      cancel, tick);
  if (!error.empty()) throw std::runtime_error(error);
  for (int k = 0; k < n_runs; ++k) {
    if (!finished[k]) continue;
    out.rows.push_back(std::move(rows[k]));
    if (kept[k]) {
      out.runs.push_back(std::move(*kept[k]));
      out.run_samples.push_back(samples[k % n_samples]);
    }
  }
  return out;
}

std::vector<SampleSummary> summarizeSamples(const MonteCarloResult& result) {
  std::vector<SampleSummary> out;
  std::map<int, double> depth;
  for (const TargetPlan& p : result.plans) depth[p.target.id] = p.target.depth_mm;
  // Rows of one group are contiguous (targets, then task, then controller, then sample).
  for (std::size_t a = 0; a < result.rows.size();) {
    const SampleRow& first = result.rows[a];
    std::size_t b = a;
    while (b < result.rows.size() && result.rows[b].target == first.target &&
           result.rows[b].task == first.task && result.rows[b].controller == first.controller) {
      ++b;
    }
    SampleSummary s;
    s.target = first.target;
    s.depth_mm = depth.count(first.target) ? depth.at(first.target) : 0.0;
    s.task = first.task;
    s.controller = first.controller;
    s.n = static_cast<int>(b - a);
    std::vector<double> pass, err, pb, pt, st;
    int ok = 0, hit = 0;
    for (std::size_t i = a; i < b; ++i) {
      const SampleRow& r = result.rows[i];
      ok += r.success;
      hit += r.hit;
      pass.push_back(r.pass_distance_mm);
      err.push_back(r.final_err_mm);
      pb.push_back(r.p_base);
      pt.push_back(r.p_template);
      st.push_back(r.min_stretch);
    }
    s.success_rate = static_cast<double>(ok) / s.n;
    s.hit_rate = static_cast<double>(hit) / s.n;
    s.pass_distance_p50_mm = quantile(pass, 0.5);
    s.pass_distance_p95_mm = quantile(pass, 0.95);
    s.final_err_p95_mm = quantile(err, 0.95);
    s.p_base_p50 = quantile(pb, 0.5);
    s.p_base_p95 = quantile(pb, 0.95);
    s.p_template_p50 = quantile(pt, 0.5);
    s.p_template_p95 = quantile(pt, 0.95);
    s.min_stretch_p05 = quantile(st, 0.05);
    out.push_back(s);
    a = b;
  }
  return out;
}

}  // namespace needlelab
