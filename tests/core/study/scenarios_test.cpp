// Every scenario phantom of phantoms/scenarios/ loads, describes itself and runs in a study
// and a (small) Monte-Carlo campaign, with the moving tissue reported in its run files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "io/phantom_file.h"
#include "io/study_files.h"
#include "study/monte_carlo.h"
#include "study/study.h"

namespace needlelab {
namespace {

std::vector<std::filesystem::path> scenarioFiles() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(NEEDLELAB_PHANTOM_DIR "/scenarios")) {
    if (e.path().extension() == ".json") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Scenarios, AtLeastTheSixOfTheIssueAreThere) {
  std::set<std::string> names;
  for (const auto& f : scenarioFiles()) names.insert(f.stem().string());
  for (const char* n : {"paper", "grid", "grid-worst", "drift-lateral", "push-axial", "elastic-gland"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
  EXPECT_GE(names.size(), 6u);
}

TEST(Scenarios, EveryOneLoadsAndRunsTheDeepestTargetWithAndWithoutSteering) {
  for (const auto& file : scenarioFiles()) {
    SCOPED_TRACE(file.string());
    const Phantom p = loadPhantom(file);
    EXPECT_FALSE(p.description.empty());
    EXPECT_EQ(p.targets.size(), 12u);
    StudySpec spec;
    spec.target_ids = {9};
    spec.controllers = {"none", "mech+50"};
    spec.jobs = 2;
    const std::vector<RunResult> runs = runStudy(p, spec);
    ASSERT_EQ(runs.size(), 4u);
    // A gland that gives way (a supported layer) retreats as point stabilisation pushes toward
    // its target: that run may end at the step limit, but close to the moved target
    // (docs/scenarios_discussion.md).
    const bool gives_way = std::any_of(p.scene.motion.begin(), p.scene.motion.end(),
                                       [](const LayerMotion& m) { return m.supported(); });
    for (const RunResult& r : runs) {
      const bool chases = gives_way && r.task == Task::kPointStabilization && r.controller != "none";
      EXPECT_TRUE(r.stop == StopReason::kGoalReached || r.stop == StopReason::kAtDepth ||
                  (chases && r.stop == StopReason::kStepLimit))
          << r.controller << " " << taskName(r.task) << ": " << r.message;
      if (chases) {
        EXPECT_LT(r.final_err_mm, 0.5) << r.message;
      }
      // The moving layers' columns are in the run file exactly when the tissue moves.
      const std::string csv = runStepsCsv(r);
      EXPECT_EQ(csv.find("prostate_lateral_mm,prostate_axial_mm") != std::string::npos, !p.scene.motion.empty());
    }
    const RunResult& steered = runs[1];
    EXPECT_EQ(steered.stop, StopReason::kGoalReached) << steered.message;
  }
}

TEST(Scenarios, ACampaignOnAMovingScenarioMeasuresTheMovedTarget) {
  const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/scenarios/drift-lateral.json");
  MonteCarloSpec spec;
  spec.study.target_ids = {9};
  spec.study.tasks = {Task::kPointStabilization};
  spec.study.controllers = {"none", "mech+50"};
  spec.study.jobs = 2;
  spec.samples = 3;
  spec.vary = "mu:0.3";
  spec.runs = MonteCarloSpec::KeepRuns::kNone;
  const MonteCarloResult r = runMonteCarlo(p, spec);
  ASSERT_EQ(r.rows.size(), 6u);
  for (const SampleRow& row : r.rows) {
    if (row.controller == "mech+50") {
      EXPECT_TRUE(row.success);
      EXPECT_LT(row.pass_distance_mm, 0.3);  // at the moved target
    } else {
      EXPECT_GT(row.pass_distance_mm, 1.0);  // the open loop stays near the planned one
    }
  }
}

}  // namespace
}  // namespace needlelab
