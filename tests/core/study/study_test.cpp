#include "study/study.h"

#include "io/study_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/phantom_file.h"

namespace needlelab {
namespace {

Phantom prostate() { return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json"); }

TEST(Study, ResultsDoNotDependOnTheNumberOfJobs) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {9, 1, 5};
  spec.jobs = 1;
  const auto one = runStudy(p, spec);
  spec.jobs = 3;
  const auto three = runStudy(p, spec);
  ASSERT_EQ(one.size(), 3u * 2u * 4u);
  EXPECT_EQ(studySummaryCsv(one), studySummaryCsv(three));
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(runStepsCsv(one[i]), runStepsCsv(three[i]));
  // Ascending depth: target 1 first, 9 last.
  EXPECT_EQ(one.front().plan.target.id, 1);
  EXPECT_EQ(one.back().plan.target.id, 9);
}

TEST(Study, WritesSummaryAndRunFiles) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {2};
  spec.controllers = {"data", "mech-50"};
  const auto results = runStudy(p, spec);
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_study_test";
  std::filesystem::remove_all(dir);
  writeStudy(results, dir);
  std::ifstream csv(dir / "summary.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"target", "depth_mm", "deflection_mm", "slope", "task", "controller",
                          "success", "steps", "final_err_mm", "p_base", "p_template",
                          "min_stretch", "stop_reason"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 4);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "2_path_data.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "2_point_mech-50.csv"));
  for (const RunResult& r : results) EXPECT_TRUE(r.success()) << runFileStem(r) << r.message;
  std::filesystem::remove_all(dir);
}

// The linearised ("-exact") mechanics-based controllers steer like the central-difference
// ones: every effort figure of the 12 targets × 2 tasks × ±50 % agrees to |ln P_e/P_cd| ≤ 0.02
// (the first version, whose insertion column was up to 1.8× too large, was off by up to 1.4).
TEST(Study, ExactJacobianControllersGiveTheCentralDifferenceEfforts) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.controllers = {"mech+50", "mech-50", "mech+50-exact", "mech-50-exact"};
  const auto results = runStudy(p, spec);
  ASSERT_EQ(results.size(), 12u * 2u * 4u);
  int figures = 0;
  for (std::size_t i = 0; i < results.size(); i += 4) {
    for (int c = 0; c < 2; ++c) {
      const RunResult& cd = results[i + c];
      const RunResult& exact = results[i + 2 + c];
      ASSERT_EQ(exact.controller, cd.controller + "-exact");
      ASSERT_EQ(exact.plan.target.id, cd.plan.target.id);
      EXPECT_EQ(exact.success(), cd.success());
      for (const auto& [pe, pc] : {std::pair{exact.effort.p_base, cd.effort.p_base},
                                   std::pair{exact.effort.p_template, cd.effort.p_template}}) {
        ASSERT_GT(pc, 0.0);
        EXPECT_LE(std::abs(std::log(pe / pc)), 0.02) << runFileStem(exact) << ": " << pe
                                                     << " against " << pc;
        ++figures;
      }
    }
  }
  EXPECT_EQ(figures, 96);
}

TEST(Study, RejectsUnknownTargetsAndControllers) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {42};
  try {
    validateStudySpec(p, spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target 42 is not in phantom"), std::string::npos);
  }
  spec.target_ids = {};
  spec.controllers = {"data", "magic"};
  EXPECT_THROW(validateStudySpec(p, spec), std::invalid_argument);
}

TEST(Study, CancelStopsARunningStudy) {
  // Cancel from the progress callback once a few runs are done: the study stops with the
  // finished runs only (the first version's test cancelled before it started).
  const Phantom p = prostate();
  std::atomic<bool> cancel{false};
  std::atomic<int> seen{0};
  StudySpec spec;
  spec.jobs = 2;
  const auto results = runStudy(
      p, spec,
      [&](int done, int) {
        seen = done;
        if (done >= 12 + 5) cancel = true;  // 12 plans, then 5 runs
      },
      &cancel);
  EXPECT_TRUE(cancel.load());
  EXPECT_GE(results.size(), 5u);
  EXPECT_LT(results.size(), 96u / 2);
  for (const RunResult& r : results) EXPECT_NE(r.stop, StopReason::kRunning);
}

}  // namespace
}  // namespace needlelab
