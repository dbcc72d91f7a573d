#include "study/monte_carlo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/registry.h"
#include "io/monte_carlo_files.h"
#include "io/phantom_file.h"
#include "sim/insertion.h"

namespace needlelab {
namespace {

Phantom prostate() { return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json"); }

MonteCarloSpec smallCampaign() {
  MonteCarloSpec spec;
  spec.study.target_ids = {1, 9};
  spec.study.tasks = {Task::kPointStabilization};
  spec.study.controllers = {"none", "data", "mech+50"};
  spec.samples = 6;
  spec.seed = 11;
  spec.vary = "mu:0.3,bevel:0.03";
  spec.sensor = "gaussian:0.3";
  return spec;
}

TEST(PassDistance, OnHandMadeGeometries) {
  // Core from x = 40 to 60 along y = 1 (tip at 50, slope 0).
  const TipState tip(50.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(passDistanceMm(tip, 55.0, 1.0, 20.0), 0.0);   // on the core
  EXPECT_DOUBLE_EQ(passDistanceMm(tip, 45.0, 4.0, 20.0), 3.0);   // beside it
  EXPECT_DOUBLE_EQ(passDistanceMm(tip, 64.0, 4.0, 20.0), 5.0);   // beyond its end: 3-4-5
  EXPECT_DOUBLE_EQ(passDistanceMm(tip, 50.0, -2.0, 0.0), 3.0);   // no core: the tip itself
  // Along a slope of 1: the core runs diagonally.
  const TipState slanted(0.0, 0.0, 1.0);
  EXPECT_NEAR(passDistanceMm(slanted, 3.0, 3.0, 20.0), 0.0, 1e-12);
  EXPECT_NEAR(passDistanceMm(slanted, 1.0, -1.0, 20.0), std::sqrt(2.0), 1e-12);
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({0, 10}, 0.95), 9.5);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.05), 7.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(MonteCarlo, RowsDoNotDependOnJobsOrShards) {
  const Phantom p = prostate();
  MonteCarloSpec spec = smallCampaign();
  spec.study.jobs = 1;
  const MonteCarloResult one = runMonteCarlo(p, spec);
  ASSERT_EQ(one.rows.size(), 2u * 1u * 3u * 6u);
  spec.study.jobs = 2;
  const MonteCarloResult two = runMonteCarlo(p, spec);
  EXPECT_EQ(two.rows, one.rows);
  EXPECT_EQ(samplesCsv(two), samplesCsv(one));
  // Three shards hold exactly the whole campaign's rows.
  std::vector<SampleRow> sharded;
  for (int k = 0; k < 3; ++k) {
    spec.shard_index = k;
    spec.shard_count = 3;
    const MonteCarloResult part = runMonteCarlo(p, spec);
    for (const SampleRow& r : part.rows) EXPECT_EQ(r.sample % 3, k);
    sharded.insert(sharded.end(), part.rows.begin(), part.rows.end());
  }
  ASSERT_EQ(sharded.size(), one.rows.size());
  for (const SampleRow& r : one.rows) {
    EXPECT_NE(std::find(sharded.begin(), sharded.end(), r), sharded.end()) << r.sample << " " << r.controller;
  }
  // The same sample's tissue for every controller (common random numbers).
  EXPECT_EQ(one.rows[0].params, one.rows[6].params);
}

TEST(MonteCarlo, WithoutVariationOrNoiseEverySampleIsTheNominalRun) {
  const Phantom p = prostate();
  MonteCarloSpec spec;
  spec.study.target_ids = {5};
  spec.study.controllers = {"data", "mech-50"};
  spec.samples = 3;
  const MonteCarloResult mc = runMonteCarlo(p, spec);
  const std::vector<RunResult> plain = runStudy(p, spec.study);
  ASSERT_EQ(mc.rows.size(), plain.size() * 3);
  for (std::size_t i = 0; i < mc.rows.size(); ++i) {
    const RunResult& r = plain[i / 3];
    const SampleRow& s = mc.rows[i];
    EXPECT_EQ(s.steps, r.steps);
    EXPECT_EQ(s.success, r.success());
    EXPECT_EQ(s.final_err_mm, r.final_err_mm);
    EXPECT_EQ(s.p_base, r.effort.p_base);
    EXPECT_EQ(s.p_template, r.effort.p_template);
    EXPECT_EQ(s.min_stretch, r.min_stretch);
  }
}

TEST(MonteCarlo, NoSteeringIsTheStraightInsertion) {
  const Phantom p = prostate();
  MonteCarloSpec spec;
  spec.study.target_ids = {9};
  spec.study.controllers = {"none"};
  spec.samples = 1;
  spec.runs = MonteCarloSpec::KeepRuns::kAll;
  const MonteCarloResult mc = runMonteCarlo(p, spec);
  ASSERT_EQ(mc.runs.size(), 2u);  // both tasks
  const NeedleModel model(p.scene);
  Workspace ws = model.makeWorkspace();
  for (const RunResult& run : mc.runs) {
    // It stops at the target's depth, or a hair before it where the tip is already within
    // the goal tolerance.
    const StepRecord& last = run.history.back();
    EXPECT_LE(run.plan.goal[0] - last.y_after[0], 0.25);
    const Insertion ins = insertStraight(model, last.y_after[0], run.plan.y_entry_mm, ws);
    EXPECT_NEAR(last.y_after[0], model.tip(ins.state)[0], 1e-9);
    EXPECT_NEAR(last.y_after[1], model.tip(ins.state)[1], 1e-6);
    EXPECT_EQ(run.effort.p_base, 0.0);
    EXPECT_EQ(run.effort.p_template, 0.0);
    // The plan is this insertion: it ends on the target.
    EXPECT_TRUE(run.success()) << run.message;
  }
  EXPECT_TRUE(mc.rows[0].hit);
}

TEST(MonteCarlo, SamplesCsvRoundTripsExactly) {
  const MonteCarloResult a = runMonteCarlo(prostate(), smallCampaign());
  std::vector<std::string> names;
  std::vector<SampleRow> rows;
  parseSamplesCsv(samplesCsv(a), "samples.csv", names, rows);
  EXPECT_EQ(names, a.param_names);
  EXPECT_EQ(rows, a.rows);
}

TEST(MonteCarlo, BadSpecsNameTheOption) {
  const Phantom p = prostate();
  auto error = [&](const MonteCarloSpec& s) {
    try {
      validateMonteCarloSpec(p, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MonteCarloSpec s = smallCampaign();
  EXPECT_EQ(error(s), "");
  s.shard_index = 3;
  s.shard_count = 2;
  EXPECT_NE(error(s).find("--shard: 3/2"), std::string::npos);
  s = smallCampaign();
  s.vary = "mu:-1";
  EXPECT_NE(error(s).find("--vary: 'mu:-1'"), std::string::npos);
  s = smallCampaign();
  s.vary = "mu:liver:0.1";
  EXPECT_NE(error(s).find("no layer named 'liver'"), std::string::npos);
  s = smallCampaign();
  s.sensor = "gaussian:nan";
  EXPECT_NE(error(s).find("--sensor: "), std::string::npos);
  s = smallCampaign();
  s.filter = "particle";
  EXPECT_NE(error(s).find("--filter: "), std::string::npos);
  s = smallCampaign();
  s.samples = 0;
  EXPECT_NE(error(s).find("--samples"), std::string::npos);
  // Bounded work: more runs in one process than the limit are refused before any work (2e9
  // samples used to overflow the run count and end in bad_alloc); sharding brings each
  // process under it, counted per shard.
  s = smallCampaign();
  s.study.target_ids = {9};
  s.study.tasks = {Task::kPointStabilization, Task::kPathFollowing};
  s.study.controllers = {"data", "mech"};
  s.samples = 2'000'000'000;  // × 1 target × 2 tasks × 2 controllers
  EXPECT_NE(error(s).find("--samples: 8000000000 runs in one process"), std::string::npos) << error(s);
  EXPECT_NE(error(s).find("split the campaign with --shard K/N"), std::string::npos);
  s.samples = static_cast<int>(kMaxRunsPerShard / 4);  // exactly at the limit
  EXPECT_EQ(error(s), "");
  s.samples += 1;
  EXPECT_NE(error(s).find("more than the limit of 10000000"), std::string::npos);
  s.shard_count = 2;  // each shard runs half
  EXPECT_EQ(error(s), "");
}

}  // namespace
}  // namespace needlelab
