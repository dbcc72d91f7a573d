#include "io/run_csv.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/atomic_file.h"
#include "io/phantom_file.h"
#include "io/study_files.h"
#include "study/study.h"
#include "support/fixtures.h"

namespace needlelab {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("run_csv_test_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

/// The run as the file has it again: what runStepsCsv writes of it.
RunResult resultOf(const RunFile& f, const RunResult& like) {
  RunResult back = like;
  back.history = f.run.steps;
  back.initial_inputs = f.run.initial_inputs;
  return back;
}

// Every column of the step CSV, with estimates, the general law, the bevel, the filter, the
// target sensor and a moving (and a supported) layer, is read back into its field: writing
// what was read gives the file again, character for character.
TEST(RunCsv, EveryColumnIsReadBackIntoItsField) {
  RunResult r;
  r.settings.base_budget_mm = 5.0;
  r.settings.inputs = "insert,base,template,bevel";
  r.settings.filter = "kalman";
  r.settings.target_sensor = "ultrasound:1";
  r.initial_inputs = Inputs(-150.0, 0.5, 0.25);
  r.history = {testing::everyFieldStep(0), testing::everyFieldStep(1), testing::everyFieldStep(2)};
  for (StepRecord& s : r.history) s.stop = StopReason::kRunning;
  r.history.back().stop = StopReason::kGoalReached;
  TempDir dir;
  const fs::path csv = dir.path / "run.csv";
  writeFileAtomically(csv, runStepsCsv(r, true));
  const RunFile f = readRunFile(csv);
  ASSERT_EQ(f.run.steps.size(), 3u);
  EXPECT_FALSE(f.has_metadata);
  EXPECT_EQ(f.run.label, "run");  // no sidecar: the file's stem
  EXPECT_EQ(runStepsCsv(resultOf(f, r), true), runStepsCsv(r, true));
  // What the charts read: the measured flag (step 1 unseen), cond(J) infinite, the layers.
  EXPECT_TRUE(f.run.steps[0].measured);
  EXPECT_FALSE(f.run.steps[1].measured);
  EXPECT_TRUE(std::isinf(f.run.steps[1].condition));
  ASSERT_EQ(f.run.steps[2].motion.size(), 2u);
  EXPECT_EQ(f.run.steps[2].motion[1].layer, "outer");
  ASSERT_TRUE(f.run.steps[2].motion[1].force_n.has_value());
  EXPECT_DOUBLE_EQ(*f.run.steps[2].motion[1].force_n, -3.125);
  EXPECT_FALSE(f.run.steps[2].motion[0].force_n.has_value());
  EXPECT_EQ(f.run.stop, StopReason::kGoalReached);
  // Before each move: the state after the previous one.
  EXPECT_EQ(f.run.steps[2].y_true, f.run.steps[1].y_after);
}

// A study's own files: the sidecar names the run for people, the steps are the run's.
TEST(RunCsv, AStudysRunIsReadWithItsName) {
  StudySpec spec;
  spec.target_ids = {9};
  spec.tasks = {Task::kPointStabilization};
  spec.controllers = {"mech+50"};
  const std::vector<RunResult> runs = runStudy(loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json"), spec);
  ASSERT_EQ(runs.size(), 1u);
  TempDir dir;
  writeStudy(runs, dir.path);
  const RunFile f = readRunFile(dir.path / "runs" / (runFileStem(runs[0]) + ".csv"));
  EXPECT_TRUE(f.has_metadata);
  EXPECT_EQ(f.run.label, "target 9 · point · mechanics +50 %");
  EXPECT_EQ(f.run.target_id, 9);
  EXPECT_EQ(f.run.task, Task::kPointStabilization);
  ASSERT_EQ(f.run.steps.size(), runs[0].history.size());
  EXPECT_EQ(runStepsCsv(resultOf(f, runs[0])), runStepsCsv(runs[0]));
  EXPECT_EQ(f.run.steps.back().stop, runs[0].stop);
  // Without estimates the sensor was the truth: what the charts show as "not sensed".
  EXPECT_EQ(f.run.steps[3].y_est, f.run.steps[3].y_after);
  EXPECT_TRUE(f.run.steps[3].measured);
}

std::string refusal(const std::string& text) {
  TempDir dir;
  const fs::path csv = dir.path / "bad.csv";
  writeFileAtomically(csv, text);
  try {
    (void)readRunFile(csv);
  } catch (const std::runtime_error& e) {
    std::string what = e.what();
    const std::string prefix = csv.string() + ":";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;  // the file is named first
    return what.substr(prefix.size());
  }
  ADD_FAILURE() << "read: " << text;
  return {};
}

TEST(RunCsv, WhatCannotBeReadIsRefusedNamingTheLineAndColumn) {
  const std::string header =
      "step,x_tip_mm,y_tip_mm,k_tip,x_d_mm,y_d_mm,k_d,x_base_mm,y_base_mm,y_template_mm,err_mm,dx_base_mm,"
      "dy_base_mm,dy_template_mm,jacobian_condition,damped,regulated,insertion_clipped,lateral_limited,"
      "min_stretch,stop\n";
  const std::string start = "0,0,-0.9,0,,,,-170,-0.9,-0.9,61.8,,,,,,,,,1,running\n";
  const std::string step = "1,0.5,-0.9,0,1,-0.9,0,-169.5,-0.9,-0.9,61.3,0.5,0,0,152.4,0,0,0,0,0.98,running\n";
  EXPECT_EQ(refusal(""), "1: empty file: not a NeedleLab run CSV (its header starts with step,x_tip_mm,…)");
  EXPECT_EQ(refusal("a,b\n1,2\n"),
            "1: no column 'step': not a NeedleLab run CSV (a study's runs/*.csv or File → Export run)");
  EXPECT_EQ(refusal(header), "1: no rows: the file has its header only");
  std::string bad = step;
  bad.replace(bad.find("152.4"), 5, "abc");
  EXPECT_EQ(refusal(header + start + bad), "3: column 'jacobian_condition': 'abc' is not a number");
  EXPECT_EQ(refusal(header + start + "1,0.5\n"), "3: the row has 2 cells, the header 21");
  EXPECT_EQ(refusal(header + start + step + step), "4: column 'step': '1' where the row number 2 belongs");
  std::string stop = step;
  stop.replace(stop.find("running"), 7, "bored");
  EXPECT_EQ(refusal(header + start + stop), "3: column 'stop': 'bored' is not a stop reason");
  std::string flag = step;
  flag.replace(flag.find(",0,0,0,0,0.98"), 13, ",2,0,0,0,0.98");
  EXPECT_EQ(refusal(header + start + flag), "3: column 'damped': '2' is not 0 or 1");
  std::string half = header;
  half.replace(half.find(",k_d"), 4, "");
  EXPECT_EQ(refusal(half + start), "1: the columns x_d_mm,y_d_mm,k_d come together; some are missing");
}

}  // namespace
}  // namespace needlelab
