#include "cli.h"

#include <unistd.h>

#include "io/phantom_file.h"
#include "io/session_file.h"
#include "support/small_disk.h"
#include <algorithm>
#include "control/control_run.h"
#include "control/plan.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "io/phantom_file.h"
#include "io/session_file.h"

namespace needlelab {
namespace {

struct CliRun {
  int status;
  std::string out, err;
};

CliRun cli(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int status = cli::run(args, out, err);
  return {status, out.str(), err.str()};
}

/// Runs the real executable end to end; returns its exit status and standard output.
CliRun exe(const std::string& args) {
  const std::string cmd = std::string(NEEDLELAB_EXE) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int raw = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out, ""};
}

/// The real executable with `env` (NAME=VALUE …) before it: status, stdout and stderr.
CliRun exeWithErr(const std::string& args, const std::string& env = "") {
  const auto err_file = std::filesystem::temp_directory_path() /
                        ("needlelab_cli_stderr_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = env + (env.empty() ? "" : " ") + std::string(NEEDLELAB_EXE) + " " + args +
                          " 2>" + err_file.string();
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int raw = pipe ? pclose(pipe) : -1;
  std::ifstream in(err_file);
  std::ostringstream err;
  err << in.rdbuf();
  std::filesystem::remove(err_file);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out, err.str()};
}

/// A scratch directory of the test's own, removed when it ends.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::string operator/(const std::string& name) const {
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

TEST(Cli, InsertPrintsJsonWithTheTipState) {
  const CliRun r = exe("insert --depth 40.22 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_NEAR(j["tip"]["x_mm"].get<double>(), 40.22, 1e-9);
  EXPECT_LT(j["tip"]["y_mm"].get<double>(), -0.5);   // bends toward the bevel
  EXPECT_LT(j["tip"]["slope"].get<double>(), 0.0);
  EXPECT_GT(j["min_stretch"].get<double>(), 0.5);
  EXPECT_LE(j["min_stretch"].get<double>(), 1.0);
}

TEST(Cli, EntryOffsetTranslatesTheTip) {
  const auto a = nlohmann::json::parse(cli({"insert", "--depth", "30", "--json"}).out);
  const auto b =
      nlohmann::json::parse(cli({"insert", "--depth", "30", "--y-entry", "2", "--json"}).out);
  EXPECT_NEAR(b["tip"]["y_mm"].get<double>() - a["tip"]["y_mm"].get<double>(), 2.0, 1e-9);
}

TEST(Cli, SolveMovesBaseAndTemplate) {
  const CliRun r = cli({"solve", "--depth", "50", "--base-y", "1", "--template-y", "3", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["inputs"]["y_base_mm"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["inputs"]["y_template_mm"].get<double>(), 3.0);
  const auto straight = nlohmann::json::parse(cli({"insert", "--depth", "50", "--json"}).out);
  // Pushing the template up lifts the tip.
  EXPECT_GT(j["tip"]["y_mm"].get<double>(), straight["tip"]["y_mm"].get<double>() + 0.5);
}

TEST(Cli, APhantomLayerWithoutLoadIsWarnedAndTheCommandGoesOn) {
  // Issue 23, item 3: μ = 0 is in range but carries no load; the command says so on stderr.
  EXPECT_EQ(cli({"insert", "--depth", "40", "--json"}).err, "");
  nlohmann::json p = nlohmann::json::parse(std::ifstream(std::string(NEEDLELAB_PHANTOM_DIR) + "/prostate.json"));
  for (auto& l : p["layers"]) {
    if (l["name"] == "prostate") l["mu_pa"] = 0.0;
  }
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("needlelab_mu0_" + std::to_string(::getpid()) + ".json")).string();
  { std::ofstream(file) << p.dump(1); }
  const CliRun r = cli({"insert", "--phantom", file, "--depth", "60", "--json"});
  std::filesystem::remove(file);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("needlelab: warning: " + file + ": prostate: μ = 0 Pa, the layer carries no load"),
            std::string::npos) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["converged"].get<bool>());
}

TEST(Cli, InsertAndSolveReportAMovingTissuesDisplacement) {
  // Without motion nothing is added; drift-push ramps the prostate by (5, 3) mm over tip depths
  // 20.5–40 mm: half-way at 30.25 mm, fully at 50 mm.
  EXPECT_FALSE(nlohmann::json::parse(cli({"insert", "--depth", "50", "--json"}).out).contains("motion"));
  const std::string file = std::string(NEEDLELAB_PHANTOM_DIR) + "/scenarios/drift-push.json";
  const CliRun half = cli({"insert", "--phantom", file, "--depth", "30.25", "--json"});
  ASSERT_EQ(half.status, 0) << half.err;
  const auto m = nlohmann::json::parse(half.out)["motion"];
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0]["layer"], "prostate");
  EXPECT_NEAR(m[0]["lateral_mm"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(m[0]["axial_mm"].get<double>(), 2.5, 1e-12);
  const CliRun full = cli({"solve", "--phantom", file, "--depth", "50", "--base-y", "1", "--template-y", "0", "--json"});
  ASSERT_EQ(full.status, 0) << full.err;
  const auto f = nlohmann::json::parse(full.out)["motion"][0];
  EXPECT_DOUBLE_EQ(f["lateral_mm"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(f["axial_mm"].get<double>(), 5.0);
  const CliRun text = cli({"insert", "--phantom", file, "--depth", "50"});
  EXPECT_NE(text.out.find("motion        prostate: lateral 3.0000 mm, axial 5.0000 mm"), std::string::npos) << text.out;
}

TEST(Cli, SolveReportsASupportedLayersDisplacementAndForce) {
  // elastic-gland: the prostate on a lateral spring; K·u = force_n, and a prescribed
  // motion's entry has no force_n.
  const std::string file = std::string(NEEDLELAB_PHANTOM_DIR) + "/scenarios/elastic-gland.json";
  const CliRun r = cli({"solve", "--phantom", file, "--depth", "60", "--base-y", "1.5", "--template-y", "-1", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out)["motion"];
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0]["layer"], "prostate");
  const double k = loadPhantom(file).scene.motion.at(0).support_n_per_mm.value();
  EXPECT_GT(std::abs(m[0]["lateral_mm"].get<double>()), 0.1);
  EXPECT_NEAR(k * m[0]["lateral_mm"].get<double>(), m[0]["force_n"].get<double>(), 1e-8);
  const CliRun text = cli({"solve", "--phantom", file, "--depth", "60", "--base-y", "1.5", "--template-y", "-1"});
  EXPECT_NE(text.out.find("support force"), std::string::npos) << text.out;
  const std::string drift = std::string(NEEDLELAB_PHANTOM_DIR) + "/scenarios/drift-push.json";
  EXPECT_FALSE(nlohmann::json::parse(cli({"insert", "--phantom", drift, "--depth", "50", "--json"}).out)["motion"][0]
                   .contains("force_n"));
}

TEST(Cli, LateralInputsHaveTheModelsRange) {
  // Far off the axis rounding ate the deflection: --y-entry 1e12 "converged" with slope
  // -0.552 (-0.040 at 0) and --base-y 1e6 gave slope 927.
  CliRun r = cli({"insert", "--depth", "30", "--y-entry", "1e12"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("--y-entry: 1e+12 mm is outside [-100, 100] mm"), std::string::npos)
      << r.err;
  r = cli({"solve", "--depth", "50", "--base-y", "1e6", "--template-y", "0"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("--base-y: 1000000 mm is outside [-100, 100] mm"), std::string::npos)
      << r.err;
  r = cli({"solve", "--depth", "50", "--base-y", "0", "--template-y", "-100.5"});
  EXPECT_NE(r.err.find("--template-y: -100.5 mm is outside [-100, 100] mm"), std::string::npos)
      << r.err;
  // In range, but further from the entry than a small-deflection beam of 170 mm bends.
  r = cli({"solve", "--depth", "50", "--y-entry", "20", "--base-y", "-15", "--template-y", "20"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("--base-y: 35 mm from the entry offset is more than 34 mm (0.2 × the needle "
                       "length 170 mm"),
            std::string::npos)
      << r.err;
  // At the ends of the range a pure shift translates the result to within the solver's
  // tolerance (its rounding floor grows with ‖d‖∞: 2e-6 mm at 100 mm, 2e-4 mm at 1e6 mm, and
  // at 1e10 mm the slope's sign flips).
  const auto at0 = nlohmann::json::parse(cli({"insert", "--depth", "30", "--json"}).out);
  for (const char* y : {"100", "-100"}) {
    const CliRun shifted = cli({"insert", "--depth", "30", "--y-entry", y, "--json"});
    ASSERT_EQ(shifted.status, 0) << shifted.err;
    const auto j = nlohmann::json::parse(shifted.out);
    EXPECT_NEAR(j["tip"]["y_mm"].get<double>() - at0["tip"]["y_mm"].get<double>(), std::stod(y),
                1e-5);
    EXPECT_NEAR(j["tip"]["slope"].get<double>(), at0["tip"]["slope"].get<double>(), 1e-6);
    EXPECT_NEAR(j["min_stretch"].get<double>(), at0["min_stretch"].get<double>(), 1e-6);
  }
  // Targets and the controller's workspace share the range.
  std::ifstream in(NEEDLELAB_DEFAULT_PHANTOM);
  auto p = nlohmann::json::parse(in);
  p["targets"][0]["y_mm"] = 500.0;
  const auto file = std::filesystem::temp_directory_path() / "needlelab_cli_far_target.json";
  std::ofstream(file) << p.dump();
  r = cli({"insert", "--depth", "30", "--phantom", file.string()});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("targets[0].y_mm: target 1 at 500 mm is outside [-100, 100] mm"),
            std::string::npos)
      << r.err;
  std::filesystem::remove(file);
}

TEST(Cli, AResultBeyondTheSmallDeflectionModelIsWarnedAbout) {
  // In range, but a prostate of 10 MPa bends the needle to slopes near 0.7: the
  // small-deflection beam (MODEL.md §2) no longer describes it, and the result said nothing.
  std::ifstream in(NEEDLELAB_DEFAULT_PHANTOM);
  auto p = nlohmann::json::parse(in);
  p["layers"][4]["mu_pa"] = 1e7;
  const auto file = std::filesystem::temp_directory_path() / "needlelab_cli_stiff.json";
  std::ofstream(file) << p.dump();
  const CliRun r = cli({"insert", "--depth", "60", "--phantom", file.string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["warnings"].size(), 1u) << r.out;
  EXPECT_NE(j["warnings"][0].get<std::string>().find(
                "beyond 0.2, the slope up to which the small-deflection model holds"),
            std::string::npos)
      << j["warnings"][0];
  EXPECT_NE(r.err.find("needlelab: warning: the needle's slope reaches"), std::string::npos)
      << r.err;
  const CliRun text = cli(
      {"solve", "--depth", "60", "--phantom", file.string(), "--base-y", "0", "--template-y", "0"});
  EXPECT_NE(text.err.find("needlelab: warning: the needle's slope reaches"), std::string::npos)
      << text.err;
  std::filesystem::remove(file);
  // The paper's phantom stays well inside: no warning.
  const CliRun ok = cli({"insert", "--depth", "60", "--json"});
  EXPECT_TRUE(nlohmann::json::parse(ok.out)["warnings"].empty()) << ok.out;
  EXPECT_EQ(ok.err, "");
}

TEST(Cli, WritesTheShapeCsv) {
  const auto file = std::filesystem::temp_directory_path() / "needlelab_cli_shape.csv";
  const CliRun r = exe("insert --depth 30 --shape-csv " + file.string());
  ASSERT_EQ(r.status, 0);
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x_mm,y_mm,slope,rest_y_mm,force_n_per_mm,stretch");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 171);  // 170 elements
  std::filesystem::remove(file);
}

TEST(Cli, BadInputGivesAMessageAndNonZeroStatus) {
  CliRun r = cli({"insert"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("--depth is required"), std::string::npos) << r.err;
  r = cli({"insert", "--depth", "abc"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("--depth: 'abc' is not a finite decimal number"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Try 'needlelab insert --help'"), std::string::npos) << r.err;
  // Numbers are decimal and whole; the option is named.
  for (const char* bad : {"0x10", "1e400", "nan", "30mm", "+30"}) {
    r = cli({"insert", "--depth", bad});
    EXPECT_EQ(r.status, cli::kExitUsage) << bad;
    EXPECT_NE(r.err.find("--depth: '" + std::string(bad) + "'"), std::string::npos) << r.err;
  }
  r = cli({"study", "--out", "/tmp/never", "--jobs", "2x"});
  EXPECT_NE(r.err.find("--jobs: '2x' is not a decimal integer"), std::string::npos) << r.err;
  r = cli({"insert", "--depth", "30", "--bogus"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  r = cli({"frobnicate"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;

  const auto bad = std::filesystem::temp_directory_path() / "needlelab_cli_bad.json";
  std::ofstream(bad) << "{\"needle\": {}}";
  r = cli({"insert", "--depth", "30", "--phantom", bad.string()});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find(bad.string() + ": needle.length_mm: missing field"), std::string::npos)
      << r.err;
  std::filesystem::remove(bad);
}

TEST(Cli, NonConvergenceExitsWithItsOwnStatus) {
  // A phantom whose solver may iterate only once cannot converge once tissue is cut.
  std::ifstream in(NEEDLELAB_DEFAULT_PHANTOM);
  auto j = nlohmann::json::parse(in);
  j["solver"] = {{"max_newton_iterations", 1}, {"max_halvings", 0}, {"residual_tol", 1e-14}};
  const auto file = std::filesystem::temp_directory_path() / "needlelab_cli_noconv.json";
  std::ofstream(file) << j.dump();
  const CliRun r = cli({"insert", "--depth", "30", "--phantom", file.string(), "--json"});
  EXPECT_EQ(r.status, cli::kExitNotConverged);
  EXPECT_FALSE(nlohmann::json::parse(r.out)["converged"].get<bool>());
  EXPECT_NE(r.err.find("did not converge"), std::string::npos);
  std::filesystem::remove(file);
}

/// Output of a shell command (the PDF tools).
std::string shell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>/dev/null").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  if (pipe) pclose(pipe);
  return out;
}

TEST(Cli, ReportWritesAPdfWithEveryTargetAndItsCsv) {
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_cli_report";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // A session's phantom with one target near the urethra.
  const std::string session = (dir / "plan.nlsession").string();
  ASSERT_EQ(exe("session --out " + session + " --add-target 40.0,9,40 --target 40").status, 0);
  std::filesystem::create_directories(dir / "out");  // outputs never create missing directories
  const CliRun r = exe("report --session " + session + " --out " + (dir / "out" / "plan.pdf").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("13 targets (1 with warnings; controller data)"), std::string::npos) << r.out;
  const std::string pdf = (dir / "out" / "plan.pdf").string();
  ASSERT_TRUE(std::filesystem::exists(pdf));
  EXPECT_NE(shell("pdfinfo " + pdf).find("Pages:"), std::string::npos);
  const std::string text = shell("pdftotext -layout " + pdf + " -");
  EXPECT_NE(text.find("comes from a simulation"), std::string::npos) << text;
  EXPECT_NE(text.find(session), std::string::npos);
  // Every target's row: its id, then its depth.
  const Phantom phantom = loadSession(session).phantom;
  for (const Target& t : phantom.targets) {
    std::ostringstream row;
    row << t.id << ' ';
    char depth_text[32];
    std::snprintf(depth_text, sizeof depth_text, "%.2f", t.depth_mm);
    const std::string depth = depth_text;
    bool found = false;
    for (std::size_t at = text.find(row.str()); at != std::string::npos; at = text.find(row.str(), at + 1)) {
      const std::size_t line_end = text.find('\n', at);
      found |= text.substr(at, line_end - at).find(depth) != std::string::npos &&
               (at == 0 || text[at - 1] == '\n' || text[at - 1] == ' ');
    }
    EXPECT_TRUE(found) << "target " << t.id << " (" << depth << " mm) not in the PDF's table";
  }
  EXPECT_NE(text.find("urethra"), std::string::npos);
  // plan.csv beside it, one row per target.
  std::ifstream csv(dir / "out" / "plan.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 14);
  // Bad input: not a PDF name, an unknown controller; nothing written.
  EXPECT_EQ(exe("report --out " + (dir / "x.png").string()).status, cli::kExitUsage);
  EXPECT_EQ(exe("report --controller magic --out " + (dir / "y.pdf").string()).status, cli::kExitUsage);
  EXPECT_FALSE(std::filesystem::exists(dir / "y.pdf"));
  EXPECT_FALSE(std::filesystem::exists(dir / "y.csv"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, ReportOfASessionRunsItsControllerWithEverySetting) {
  // Example 5's controller keeps a minimum stretch of 0.95: its point-stabilisation run of
  // target 8 stays above 0.9, where the unconstrained mechanics-based run drops to 0.86.
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_cli_report_session";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string session =
      std::string(NEEDLELAB_PHANTOM_DIR) + "/../resources/examples/5-minimum-stretch.nlsession";
  auto pointStretchOf8 = [&](const std::string& args) {
    const CliRun r = exe("report --session " + session + " --jobs 2 --out " + (dir / "r.pdf").string() + args);
    EXPECT_EQ(r.status, 0) << r.out;
    std::ifstream csv(dir / "r.csv");
    std::string header, line;
    std::getline(csv, header);
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
    const auto at = std::find(names.begin(), names.end(), "point_min_stretch") - names.begin();
    while (std::getline(csv, line)) {
      if (line.rfind("8,", 0) != 0) continue;
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      return std::stod(cells.at(static_cast<std::size_t>(at)));
    }
    ADD_FAILURE() << "no row for target 8";
    return 0.0;
  };
  const ControllerSettings s = loadSession(session).controller;
  ASSERT_EQ(s.min_stretch, 0.95);
  // The same run in process, as the window makes it.
  const Phantom phantom = loadSession(session).phantom;
  const NeedleModel plant(phantom.scene);
  ControlRun run(plant, planTarget(plant, *phantom.findTarget(8)), Task::kPointStabilization, s);
  run.runToEnd();
  double run_min = 1.0;
  for (const StepRecord& r : run.history()) run_min = std::min(run_min, r.min_stretch);
  EXPECT_NEAR(pointStretchOf8(""), run_min, 1e-7);
  EXPECT_GT(run_min, 0.9);
  // --controller names a controller with its defaults instead.
  EXPECT_LT(pointStretchOf8(" --controller mech"), 0.9);
  std::filesystem::remove_all(dir);
}

TEST(Cli, CalibrateWritesPhantomReportAndPlot) {
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_cli_calibrate";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);  // outputs never create missing directories
  const std::string data = std::string(NEEDLELAB_PHANTOM_DIR) + "/measurements/paper_deflection.csv";
  const CliRun r = exe("calibrate --quiet --data " + data + " --fit bevel,mu-scale --loss huber:0.5 --out " +
                       (dir / "cal.json").string() + " --report " + (dir / "report").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("NOT IDENTIFIABLE"), std::string::npos) << r.out;
  std::ifstream report(dir / "report" / "calibration.json");
  const auto j = nlohmann::json::parse(report);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["loss"], "huber:0.5");
  EXPECT_LT(j["residual_rms_after_mm"].get<double>(), j["residual_rms_before_mm"].get<double>());
  EXPECT_EQ(j["parameters"].size(), 2u);
  EXPECT_EQ(j["residuals"].size(), 10u);
  EXPECT_TRUE(std::filesystem::exists(dir / "report" / "calibration.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report" / "calibration.svg"));
  // The calibrated phantom loads and carries the fitted bevel offset.
  std::ifstream cal(dir / "cal.json");
  const auto p = nlohmann::json::parse(cal);
  EXPECT_NEAR(p["bevel"]["offset_mm"].get<double>(), j["parameters"][0]["value"].get<double>(), 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(Cli, CalibrateRejectsBadMeasurements) {
  const auto file = std::filesystem::temp_directory_path() / "needlelab_cli_bad.csv";
  std::ofstream(file) << "depth_mm,y_mm\n30,-1\n40,oops\n";
  const CliRun r = cli({"calibrate", "--data", file.string(), "--out", "/tmp/never.json"});
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find(file.string() + ":3: column 'y_mm': 'oops' is not a finite decimal number"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never.json"));
  // A bad fit list with good data: the fit list's own error (the first version's test gave
  // bad data too, so it never reached the fit list).
  const std::string good = std::string(NEEDLELAB_PHANTOM_DIR) + "/measurements/paper_deflection.csv";
  const CliRun bad_fit = cli({"calibrate", "--data", good, "--out", "/tmp/never.json", "--fit", "mu:liver"});
  EXPECT_EQ(bad_fit.status, cli::kExitUsage);
  EXPECT_NE(bad_fit.err.find("--fit: "), std::string::npos) << bad_fit.err;
  EXPECT_NE(bad_fit.err.find("no layer named 'liver'"), std::string::npos) << bad_fit.err;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never.json"));
  const CliRun bad_loss = cli({"calibrate", "--data", good, "--out", "/tmp/never.json", "--loss", "huber:-2"});
  EXPECT_EQ(bad_loss.status, cli::kExitUsage);
  EXPECT_NE(bad_loss.err.find("--loss: 'huber:-2': the scale S must be a number of mm above 0"),
            std::string::npos)
      << bad_loss.err;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never.json"));
  // A scale whose loss rounds to 0 (the fit "converged" after 0 iterations at -nan and wrote
  // the unfitted phantom) or underflows is refused before fitting.
  for (const char* loss : {"cauchy:1e8", "cauchy:1e-6", "cauchy:1e-300", "huber:1e200"}) {
    const CliRun r_loss =
        cli({"calibrate", "--data", good, "--out", "/tmp/never.json", "--loss", loss});
    EXPECT_EQ(r_loss.status, cli::kExitUsage) << loss;
    EXPECT_NE(r_loss.err.find("--loss: '" + std::string(loss) +
                              "': the scale S must lie in [0.001, 1000] mm"),
              std::string::npos)
        << r_loss.err;
    EXPECT_FALSE(std::filesystem::exists("/tmp/never.json"));
  }
  std::filesystem::remove(file);
}

/// The bytes of a file ("" when it cannot be read).
std::string bytesOf(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The names in a directory, sorted.
std::vector<std::string> namesIn(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}


TEST(CliFullDisk, ReportFailsAndKeepsTheOldPdfAndCsv) {
  testing::SmallDisk disk(2048);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const auto pdf = disk.path() / "plan.pdf", csv = disk.path() / "plan.csv";
  ASSERT_EQ(exe("report --jobs 2 --out " + pdf.string()).status, 0);
  const std::string old_pdf = bytesOf(pdf), old_csv = bytesOf(csv);
  ASSERT_GT(old_pdf.size(), 1000u);
  // Room for the CSV but not for the PDF: the report fails, names the file and the reason,
  // and both old files stay whole (today's main exits 0 with a truncated PDF).
  disk.leave(old_pdf.size() / 2);
  const CliRun r = exeWithErr("report --jobs 2 --out " + pdf.string());
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(pdf.string()), std::string::npos) << r.err;
  EXPECT_EQ(bytesOf(pdf), old_pdf);
  EXPECT_EQ(bytesOf(csv), old_csv);
  EXPECT_EQ(namesIn(disk.path()), (std::vector<std::string>{"ballast", "plan.csv", "plan.pdf"}));
}

TEST(CliFullDisk, ScreenshotFailsAndKeepsTheOldPng) {
  testing::SmallDisk disk(2048);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const auto png = disk.path() / "window.png";
  ASSERT_EQ(exe("screenshot --phantom " NEEDLELAB_DEFAULT_PHANTOM " --size 800x600 --out " + png.string()).status, 0);
  const std::string old_png = bytesOf(png);
  ASSERT_GT(old_png.size(), 1000u);
  disk.leave(old_png.size() / 4);
  const CliRun r = exeWithErr("screenshot --phantom " NEEDLELAB_DEFAULT_PHANTOM " --size 800x600 --out " + png.string());
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(bytesOf(png), old_png);
  EXPECT_EQ(namesIn(disk.path()), (std::vector<std::string>{"ballast", "window.png"}));
}

TEST(CliFullDisk, StudyFailsAndKeepsTheOldStudyWhole) {
  testing::SmallDisk disk(4096);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const auto out = disk.path() / "study";
  const std::string args = "study --quiet --targets 9,8 --tasks point --controllers data --out " + out.string();
  ASSERT_EQ(exe(args).status, 0);
  const std::string old_summary = bytesOf(out / "summary.csv");
  const std::vector<std::string> old_runs = namesIn(out / "runs");
  ASSERT_EQ(old_runs.size(), 4u);  // two runs and their sidecars
  // Room for a summary, not for the runs: the old study stays as it was (today's main
  // replaced the summary first and then failed on the runs).
  disk.leave(4 * 1024);
  const CliRun r = exeWithErr(args);
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(bytesOf(out / "summary.csv"), old_summary);
  EXPECT_EQ(namesIn(out / "runs"), old_runs);
  EXPECT_EQ(namesIn(disk.path()), (std::vector<std::string>{"ballast", "study"}));  // no temporary
}

TEST(Cli, AStudyDirectoryNeverMixesTwoStudies) {
  const auto root = std::filesystem::temp_directory_path() / "needlelab_cli_mixed";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const std::string dir = (root / "out").string();
  // A campaign, then a plain study into the same directory: nothing of the campaign is left.
  ASSERT_EQ(cli({"study", "--quiet", "--targets", "9", "--tasks", "point", "--controllers", "data", "--samples", "2",
                 "--out", dir}).status, 0);
  ASSERT_TRUE(std::filesystem::exists(root / "out" / "manifest.json"));
  ASSERT_EQ(cli({"study", "--quiet", "--targets", "9", "--tasks", "point", "--controllers", "data", "--out", dir}).status, 0);
  EXPECT_EQ(namesIn(root / "out"), (std::vector<std::string>{"runs", "summary.csv", "summary.md"}));
  for (const std::string& run : namesIn(root / "out" / "runs")) EXPECT_EQ(run.find("_s"), std::string::npos) << run;
  // And a shard into the study's directory: no summary of the study beside the shard.
  ASSERT_EQ(cli({"study", "--quiet", "--targets", "9", "--tasks", "point", "--controllers", "data", "--samples", "2",
                 "--shard", "0/2", "--out", dir}).status, 0);
  EXPECT_EQ(namesIn(root / "out"), (std::vector<std::string>{"manifest.json", "runs", "samples.csv"}));
  // A directory holding someone's files is refused before any work, and kept.
  std::filesystem::create_directories(root / "mine");
  std::ofstream(root / "mine" / "notes.txt") << "mine";
  const CliRun refused = cli({"study", "--quiet", "--targets", "9", "--out", (root / "mine").string()});
  EXPECT_EQ(refused.status, cli::kExitUsage);
  EXPECT_NE(refused.err.find("holds 'notes.txt'"), std::string::npos) << refused.err;
  EXPECT_EQ(namesIn(root / "mine"), std::vector<std::string>{"notes.txt"});
  std::filesystem::remove_all(root);
}

TEST(Cli, NoOutputIsWrittenOverAnInput) {
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_cli_over_inputs";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto phantom = dir / "p.json";
  std::filesystem::copy_file(NEEDLELAB_DEFAULT_PHANTOM, phantom);
  std::filesystem::create_symlink(phantom, dir / "link.json");
  const std::string original = bytesOf(phantom);
  auto refused = [&](const std::vector<std::string>& args, const std::string& what) {
    std::string line;
    for (const std::string& a : args) line += (line.empty() ? "" : " ") + a;
    const CliRun r = exeWithErr(line);  // the executable: screenshot and report need its window
    EXPECT_EQ(r.status, cli::kExitUsage) << what;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  };
  const std::string p = phantom.string();
  refused({"screenshot", "--phantom", p, "--out", p}, "is not a .png file");
  refused({"session", "--phantom", p, "--out", p}, "is not a .nlsession file");
  refused({"calibrate", "--phantom", p, "--data", NEEDLELAB_PHANTOM_DIR "/measurements/paper_deflection.csv", "--out",
           (dir / "link.json").string()},
          "is the input of --phantom");
  refused({"insert", "--phantom", p, "--depth", "30", "--shape-csv", p}, "is not a .csv file");
  refused({"study", "--phantom", p, "--out", dir.string()}, "holds the input of --phantom");
  // The report's CSV beside the PDF would replace the phantom (q.csv as phantom file).
  const auto q = dir / "q.csv";
  std::filesystem::copy_file(phantom, q);
  refused({"report", "--phantom", q.string(), "--out", (dir / "q.pdf").string()}, "is the input of --phantom");
  EXPECT_EQ(bytesOf(q), original);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.pdf"));
  // A merge into one of its own shards.
  const std::string s0 = (dir / "s0").string(), s1 = (dir / "s1").string();
  for (const auto& [k, s] : {std::pair{"0/2", s0}, std::pair{"1/2", s1}}) {
    ASSERT_EQ(cli({"study", "--quiet", "--targets", "9", "--tasks", "point", "--controllers", "data", "--samples", "2",
                   "--shard", k, "--out", s}).status, 0);
  }
  const std::string shard0 = bytesOf(dir / "s0" / "samples.csv");
  const CliRun merge = cli({"merge", "--out", s0, s0, s1});
  EXPECT_EQ(merge.status, cli::kExitUsage);
  EXPECT_NE(merge.err.find("is the input of a shard"), std::string::npos) << merge.err;
  EXPECT_EQ(bytesOf(dir / "s0" / "samples.csv"), shard0);
  EXPECT_EQ(cli({"merge", "--out", (dir / "merged").string(), s0, s1}).status, 0);  // and it still merges
  EXPECT_EQ(bytesOf(phantom), original);
  std::filesystem::remove_all(dir);
}

TEST(Cli, AReportChecksBothOfItsFilesBeforeWritingEither) {
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_cli_report_pair";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "x.csv");  // where the CSV should go: a directory
  const CliRun r = exeWithErr("report --out " + (dir / "x.pdf").string());
  EXPECT_EQ(r.status, cli::kExitUsage);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.pdf"));
  const CliRun missing = exeWithErr("report --out " + (dir / "nowhere" / "x.pdf").string());
  EXPECT_EQ(missing.status, cli::kExitUsage);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "nowhere"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, HelpDocumentsEveryCommandAndOption) {
  const CliRun top = exe("--help");
  EXPECT_EQ(top.status, 0);
  for (const char* cmd : {"insert", "solve", "study", "calibrate", "session", "screenshot", "--session", "--version"}) {
    EXPECT_NE(top.out.find(cmd), std::string::npos) << cmd;
  }
  const CliRun all = exe("--help-all");
  EXPECT_EQ(all.status, 0);
  for (const char* opt : {"--phantom", "--depth", "--y-entry", "--base-y", "--template-y",
                          "--json", "--shape-csv", "--out", "--targets", "--tasks", "--controllers",
                          "--jobs", "--plots", "--data", "--fit", "--report", "--max-iterations",
                          "--steps", "--size"}) {
    EXPECT_NE(all.out.find(opt), std::string::npos) << opt;
  }
  const CliRun study = cli({"study", "--help"});
  EXPECT_EQ(study.status, 0);
  EXPECT_NE(study.out.find("--controllers"), std::string::npos);
  EXPECT_EQ(study.out.find("--depth"), std::string::npos);  // per-command help is that command's
}

TEST(Cli, VersionIsTheProjects) {
  const CliRun r = cli({"--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "needlelab " NEEDLELAB_VERSION "\n");
}

TEST(Cli, ListsAreCheckedForEmptyAndRepeatedItems) {
  for (const auto& [option, value, what] :
       {std::tuple{"--targets", "1,1", "'1' is listed twice"}, std::tuple{"--targets", "", "empty list"},
        std::tuple{"--controllers", "data,data", "'data' is listed twice"},
        std::tuple{"--tasks", "path,,point", "empty item"}}) {
    const CliRun r = cli({"study", "--out", "/tmp/needlelab_never", option, value});
    EXPECT_EQ(r.status, cli::kExitUsage) << option << " " << value;
    EXPECT_NE(r.err.find(std::string(option) + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/needlelab_never"));
}

/// Every file below dir, relative path → bytes.
std::map<std::string, std::string> filesOf(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    out[std::filesystem::relative(e.path(), dir).string()] = s.str();
  }
  return out;
}

TEST(Cli, ThreeShardsInSeparateProcessesMergeToTheWholeCampaign) {
  const auto root = std::filesystem::temp_directory_path() / "needlelab_cli_shards";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const std::string campaign =
      "study --quiet --samples 7 --seed 5 --targets 2,9 --tasks point --controllers none,data,mech-50 "
      "--vary mu:0.3,boundary:0.5 --sensor ultrasound:1.2:0.1 --filter kalman --phantom " +
      std::string(NEEDLELAB_DEFAULT_PHANTOM);
  ASSERT_EQ(exe(campaign + " --out " + (root / "whole").string()).status, 0);
  std::string merge = "merge --out " + (root / "merged").string();
  for (int k = 0; k < 3; ++k) {
    const std::string shard = (root / ("shard" + std::to_string(k))).string();
    ASSERT_EQ(exe(campaign + " --shard " + std::to_string(k) + "/3 --out " + shard).status, 0) << k;
    EXPECT_FALSE(std::filesystem::exists(shard + "/summary.csv"));  // a shard is not a summary
    merge += " " + shard;
  }
  ASSERT_EQ(exe(merge).status, 0);
  const auto whole = filesOf(root / "whole");
  const auto merged = filesOf(root / "merged");
  ASSERT_EQ(whole.size(), merged.size());
  for (const auto& [name, bytes] : whole) {
    ASSERT_TRUE(merged.count(name)) << name;
    EXPECT_EQ(merged.at(name), bytes) << name << " differs";
  }
  EXPECT_TRUE(whole.count("samples.csv") && whole.count("summary.md") && whole.count("manifest.json"));
  // A missing shard is refused.
  const CliRun missing = cli({"merge", "--out", (root / "bad").string(), (root / "shard0").string(),
                              (root / "shard2").string()});
  EXPECT_EQ(missing.status, cli::kExitUsage);
  EXPECT_NE(missing.err.find("shard 1/3 is missing"), std::string::npos) << missing.err;
  std::filesystem::remove_all(root);
}

TEST(Cli, CampaignOptionsAreCheckedAndNamed) {
  for (const auto& [args, what] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--samples", "3", "--shard", "3/2"}, "--shard: 3/2"},
           {{"--samples", "3", "--vary", "mu:-1"}, "--vary: 'mu:-1'"},
           {{"--samples", "3", "--vary", "mu:liver:0.2"}, "no layer named 'liver'"},
           {{"--samples", "3", "--sensor", "gaussian:nan"}, "--sensor: "},
           {{"--samples", "3", "--filter", "magic"}, "--filter: "},
           {{"--samples", "0"}, "--samples: must be at least 1"},
           {{"--samples", "3", "--seed", "-1"}, "--seed: "},
           {{"--vary", "mu:0.3"}, "--vary needs --samples"}}) {
    std::vector<std::string> full = {"study", "--out", "/tmp/needlelab_never_mc"};
    full.insert(full.end(), args.begin(), args.end());
    const CliRun r = cli(full);
    EXPECT_EQ(r.status, cli::kExitUsage) << what;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/needlelab_never_mc"));
}

TEST(Cli, LawOptionsAreCheckedAndNamed) {
  for (const auto& [args, what] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--inputs", "insert,elbow"}, "--inputs: 'elbow' is not one of insert, base, template"},
           {{"--outputs", ""}, "--outputs: "},
           {{"--redundancy", "max-effort"}, "--redundancy: unknown redundancy resolution"},
           {{"--template-budget", "-1"}, "--template-budget: -1 is outside [0, 500] mm"},
           {{"--base-budget", "wide"}, "--base-budget: 'wide' is not a decimal number"},
           {{"--min-stretch", "0.95"}, "--min-stretch: controller data: min_stretch: needs a mechanics-based"},
           {{"--min-stretch", "1.5", "--controllers", "mech"}, "--min-stretch: controller mech: min_stretch: 1.5 is outside"},
           {{"--target-sensor", "sonar"}, "--target-sensor: unknown target sensor 'sonar' (accepted: ideal, ultrasound:S"},
           {{"--target-sensor", "ultrasound:0"}, "--target-sensor: target sensor 'ultrasound:0': S must be > 0 mm"},
           {{"--set", "no_such=1"}, "--set no_such: unknown controller setting"},
           {{"--set", "nullspace_gain"}, "--set: 'nullspace_gain' is not KEY=VALUE"}}) {
    std::vector<std::string> full = {"study", "--out", "/tmp/needlelab_never_law"};
    full.insert(full.end(), args.begin(), args.end());
    const CliRun r = cli(full);
    EXPECT_EQ(r.status, cli::kExitUsage) << what;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/needlelab_never_law"));
}

/// Successes per controller in a study's summary.csv.
std::map<std::string, int> successesByController(const std::string& summary_csv) {
  std::ifstream f(summary_csv);
  std::string line;
  std::getline(f, line);  // header: ..., task, controller, success, ...
  std::map<std::string, int> out;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    if (cells.size() > 6) out[cells[5]] += cells[6] == "1";
  }
  return out;
}

TEST(Cli, AStudyThroughTheTemplateHolesNeedsSteering) {
  const std::string dir = "/tmp/needlelab_cli_entry_hole";
  std::filesystem::remove_all(dir);
  const CliRun r = cli({"study", "--out", dir, "--tasks", "path", "--controllers",
                        "none,data,mech+50", "--entry", "hole", "--quiet"});
  ASSERT_EQ(r.status, cli::kExitOk) << r.err;
  const std::map<std::string, int> hits = successesByController(dir + "/summary.csv");
  // Free, the open-loop insertion reaches every target; from the nearest hole it misses each
  // of the paper's 12 by 0.37–1.02 mm (more than the 0.25 mm tolerance), and steering
  // corrects it.
  EXPECT_EQ(hits.at("none"), 0);
  EXPECT_EQ(hits.at("data"), 12);
  EXPECT_EQ(hits.at("mech+50"), 12);
  // The runs start on a hole centre (5 mm pitch, reference row at 0) and say so.
  std::ifstream meta(dir + "/runs/9_path_none.meta.json");
  const nlohmann::json m = nlohmann::json::parse(meta);
  EXPECT_EQ(m["target"]["entry"], "hole");
  EXPECT_EQ(m["target"]["y_entry_mm"].get<double>(), 0.0);
  EXPECT_EQ(m["target"]["hole_row"].get<int>(), 0);
  EXPECT_NEAR(m["target"]["straight_error_mm"].get<double>(), -1.0245854, 1e-6);
  std::filesystem::remove_all(dir);
  // A bad value is refused by name, before any work.
  const CliRun bad = cli({"study", "--out", dir, "--entry", "nearest", "--quiet"});
  EXPECT_EQ(bad.status, cli::kExitUsage);
  EXPECT_NE(bad.err.find("--entry: unknown entry 'nearest' (accepted: free, hole)"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir));
  for (const char* cmd : {"report", "session", "screenshot"}) {
    EXPECT_NE(cli({cmd, "--help"}).out.find("--entry"), std::string::npos) << cmd;
  }
}

TEST(Cli, LawOptionsReachTheRuns) {
  const std::string dir = "/tmp/needlelab_cli_law";
  std::filesystem::remove_all(dir);
  const CliRun r = cli({"study", "--out", dir, "--targets", "9", "--tasks", "point", "--controllers",
                        "data-raw", "--template-budget", "10", "--inputs", "insert,base,template",
                        "--quiet"});
  ASSERT_EQ(r.status, cli::kExitOk) << r.err;
  std::ifstream f(dir + "/runs/9_point_data-raw.csv");
  std::string header, line, last;
  std::getline(f, header);
  EXPECT_NE(header.find("template_budget_active"), std::string::npos);
  double worst = 0.0;
  const std::size_t col = 9;  // y_template_mm
  while (std::getline(f, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (std::size_t i = 0; i <= col && std::getline(cells, cell, ','); ++i) {}
    if (line.rfind("0,", 0) != 0) worst = std::max(worst, std::abs(std::stod(cell) + 1.0245854));
  }
  EXPECT_LE(worst, 10.0 + 1e-6);  // y_template⁽⁰⁾ = y_entry = −1.0245854 mm for target 9
  EXPECT_GT(worst, 9.9);           // and the budget bound (unconstrained: 20 mm)
  std::filesystem::remove_all(dir);
}

TEST(Cli, SessionWritesWhatTheWindowOpensWithItsRunsAndNotes) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "needlelab_cli_session";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream notes(dir / "notes.txt");
    notes << "A lesson\n\nWhat it shows.\n\n";
  }
  const std::string file = (dir / "s.nlsession").string();
  const CliRun r = cli({"session", "--out", file, "--add-target", "50,1.5", "--target", "13", "--task",
                        "path", "--controller", "mech-50", "--notes", (dir / "notes.txt").string(),
                        "--run", "path:data", "--run", "point:mech;min_stretch=0.9"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Session s = loadSession(file);
  EXPECT_EQ(s.selected_target, 13);
  ASSERT_NE(s.phantom.findTarget(13), nullptr);
  EXPECT_DOUBLE_EQ(s.phantom.findTarget(13)->depth_mm, 50.0);
  EXPECT_EQ(s.task, Task::kPathFollowing);
  EXPECT_EQ(s.controller.model_modulus_scale, 0.5);
  EXPECT_EQ(s.notes, "A lesson\n\nWhat it shows.");
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[0].label, "target 13 · path · data-driven, regulated");
  EXPECT_EQ(s.runs[0].stop, StopReason::kGoalReached);
  EXPECT_GT(s.runs[0].steps.size(), 10u);
  EXPECT_DOUBLE_EQ(s.runs[1].controller.min_stretch, 0.9);  // the run's own setting
  EXPECT_DOUBLE_EQ(s.controller.min_stretch, 0.0);          // not the panel's
  EXPECT_EQ(s.controller.target_sensor, "ideal");
  // Bad input names the option and writes nothing.
  std::filesystem::remove(file);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--target", "99"}, {"--run", "path"}, {"--run", "sideways:data"},
        {"--run", "point:data;min_stretch=0.9"}, {"--add-target", "500,0"}, {"--set", "kp"},
        {"--target-sensor", "ultrasound:x"}}) {
    std::vector<std::string> args = {"session", "--out", file};
    args.insert(args.end(), bad.begin(), bad.end());
    const CliRun b = cli(args);
    EXPECT_EQ(b.status, 2) << bad[1];
    EXPECT_NE(b.err.find(bad[0]), std::string::npos) << b.err;
    EXPECT_FALSE(std::filesystem::exists(file)) << bad[1];
  }
  std::filesystem::remove_all(dir);
}

TEST(Cli, TheTargetSensorReachesTheSessionAndTheStudysRuns) {
  ScratchDir dir("needlelab_cli_target_sensor");
  const std::string file = dir / "s.nlsession";
  const CliRun r = cli({"session", "--out", file, "--target", "9", "--target-sensor", "ultrasound:0.8",
                        "--run", "point:mech-50"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Session s = loadSession(file);
  EXPECT_EQ(s.controller.target_sensor, "ultrasound:0.8");
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.runs[0].controller.target_sensor, "ultrasound:0.8");
  EXPECT_NE(s.runs[0].steps.back().target_est, Eigen::Vector3d::Zero());  // aimed at an estimate
  // The study: every run sees the target through it, and its step files say where it aimed.
  const std::string out = dir / "study";
  ASSERT_EQ(cli({"study", "--out", out, "--targets", "9", "--tasks", "point", "--controllers",
                 "mech-50", "--target-sensor", "ultrasound:0.8", "--quiet"})
                .status,
            0);
  std::ifstream csv(out + "/runs/9_point_mech-50.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("x_target_est_mm,y_target_est_mm"), std::string::npos) << header;
}

TEST(Cli, AScreenshotOfStepsThatCannotBeMadeFailsWithItsReason) {
  // selected_target -1 and --steps 3: nothing to step; exit 3, not a picture and 0.
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_cli_shot";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "s.nlsession").string();
  ASSERT_EQ(cli({"session", "--out", file, "--target", "9"}).status, 0);
  std::ifstream in(file);
  nlohmann::json j = nlohmann::json::parse(in);
  j["selected_target"] = -1;
  std::ofstream(file) << j.dump();
  const std::string png = (dir / "x.png").string();
  const CliRun r = exe("screenshot --session " + file + " --out " + png + " --steps 3");
  EXPECT_EQ(r.status, cli::kExitNotConverged);
  EXPECT_FALSE(std::filesystem::exists(png));
  std::filesystem::remove_all(dir);
}

TEST(Cli, AnEmptyPathIsAnErrorNamingTheOption) {
  // '' used to read as "not given": the bundled phantom was used without a word.
  ScratchDir dir("needlelab_cli_empty");
  const std::string data =
      std::string(NEEDLELAB_PHANTOM_DIR) + "/measurements/paper_deflection.csv";
  const std::string session = dir / "s.nlsession";
  ASSERT_EQ(cli({"session", "--out", session}).status, 0);
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  const std::vector<Case> cases = {
      {{"insert", "--depth", "30", "--phantom", ""}, "--phantom"},
      {{"solve", "--depth", "30", "--phantom", ""}, "--phantom"},
      {{"study", "--out", dir / "study", "--phantom", ""}, "--phantom"},
      {{"report", "--out", dir / "r.pdf", "--phantom", ""}, "--phantom"},
      {{"report", "--out", dir / "r.pdf", "--session", ""}, "--session"},
      {{"session", "--out", dir / "t.nlsession", "--phantom", ""}, "--phantom"},
      {{"session", "--out", dir / "t.nlsession", "--notes", ""}, "--notes"},
      {{"session", "--out", ""}, "--out"},
      {{"calibrate", "--data", data, "--out", dir / "c.json", "--phantom", ""}, "--phantom"},
      {{"calibrate", "--data", "", "--out", dir / "c.json"}, "--data"},
      {{"screenshot", "--session", "", "--out", dir / "x.png"}, "--session"},
      {{"--phantom", ""}, "--phantom"},
      {{"--session", ""}, "--session"},
  };
  for (const Case& c : cases) {
    const CliRun r = cli(c.args);
    std::string line;
    for (const std::string& a : c.args) line += " '" + a + "'";
    EXPECT_EQ(r.status, cli::kExitUsage) << line;
    EXPECT_NE(r.err.find(c.option + ": an empty path"), std::string::npos) << line << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "study"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.nlsession"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.json"));
}

TEST(Cli, SessionNotesAreReadLikeDocuments) {
  ScratchDir dir("needlelab_cli_notes");
  const std::string out = dir / "s.nlsession";
  const std::string fifo = dir / "notes.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = dir / "big.txt";
  std::ofstream(big) << std::string(kMaxNotesBytes + 1, 'x');
  const std::string latin1 =
      std::string(NEEDLELAB_PHANTOM_DIR) + "/../tests/core/io/hostile/notes_latin1.txt";
  struct Case {
    std::string notes, expect;
  };
  for (const Case& c :
       {Case{fifo, fifo + ": cannot read: a FIFO (named pipe)"},  // did not block
        Case{"/dev/zero", "/dev/zero: cannot read: a device"},    // did not grow
        Case{big, big + ": 1048577 bytes, more than the limit of 1 MiB"},
        Case{latin1, "notes_latin1.txt: line 3, column 4: not UTF-8 text (the byte 0xE9)"},
        Case{dir / "missing.txt", "missing.txt: cannot open file: No such file or directory"}}) {
    const CliRun r = cli({"session", "--out", out, "--notes", c.notes});
    EXPECT_EQ(r.status, cli::kExitUsage) << c.notes;
    EXPECT_EQ(r.err.find("needlelab: --notes: "), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.notes;
  }
  // Notes at the limit make a session NeedleLab opens again.
  std::ofstream(big, std::ios::trunc)
      << std::string(kMaxNotesBytes, '\x01');  // 6 bytes each, escaped
  ASSERT_EQ(cli({"session", "--out", out, "--notes", big}).status, 0);
  EXPECT_EQ(loadSession(out).notes.size(), kMaxNotesBytes);
}

TEST(Cli, CalibrateQuietPrintsNoResidualTable) {
  ScratchDir dir("needlelab_cli_quiet");
  const std::string data =
      std::string(NEEDLELAB_PHANTOM_DIR) + "/measurements/paper_deflection.csv";
  const CliRun loud = cli({"calibrate", "--data", data, "--out", dir / "a.json"});
  ASSERT_EQ(loud.status, 0) << loud.err;
  EXPECT_NE(loud.out.find("residual_after_mm"), std::string::npos) << loud.out;
  const CliRun quiet =
      cli({"calibrate", "--quiet", "--data", data, "--out", dir / "b.json", "--report", dir / "r"});
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out.find("residual_after_mm"), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("the residuals of the 10 measurements are not listed"),
            std::string::npos)
      << quiet.out;
  EXPECT_NE(quiet.out.find("std.error"), std::string::npos) << quiet.out;  // the parameters are
  std::ifstream txt(dir / "r/calibration.txt");
  std::ostringstream report;
  report << txt.rdbuf();
  EXPECT_NE(report.str().find("residual_after_mm"), std::string::npos);  // the file keeps the table
}

/// A PNG of width × height 8-bit grey pixels whose image data are cut short: a whole header
/// (signature, IHDR, the start of an IDAT) that says the size, and pixels that cannot be read.
std::string pngHeaderOnly(std::uint32_t width, std::uint32_t height) {
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto crc32 = [](const std::string& bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (const char ch : bytes) {
      c ^= static_cast<unsigned char>(ch);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
  };
  const std::string ihdr = "IHDR" + be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};
  const std::string idat = "IDAT" + std::string(16, '\x01');
  return std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + ihdr + be32(crc32(ihdr)) + be32(16) +
         idat + be32(crc32(idat));
}

TEST(Cli, AScreenshotWhoseSliceImageCannotBeReadIsRefusedWithTheReason) {
  ScratchDir dir("needlelab_cli_background");
  std::ifstream in(NEEDLELAB_DEFAULT_PHANTOM);
  const nlohmann::json base = nlohmann::json::parse(in);
  std::ofstream(dir / "huge.png", std::ios::binary) << pngHeaderOnly(20000, 20000);
  std::ofstream(dir / "truncated.png", std::ios::binary) << pngHeaderOnly(64, 64);
  struct Case {
    std::string image, expect;
  };
  for (const Case& c :
       {Case{"absent.png", "absent.png: no such file"},
        Case{"truncated.png", "truncated.png: cannot read the image"},
        Case{"huge.png", "huge.png: 20000 × 20000 pixels, more than the 67108864 pixels"}}) {
    nlohmann::json p = base;
    p["background"] = {{"file", c.image}};
    const std::string phantom = dir / "p.json";
    std::ofstream(phantom, std::ios::trunc) << p.dump();
    const std::string png = dir / "shot.png";
    const CliRun r = exeWithErr("screenshot --size 400x300 --phantom " + phantom + " --out " + png);
    EXPECT_EQ(r.status, 2) << c.image << ": " << r.err;  // refused: not the plan asked for
    EXPECT_FALSE(std::filesystem::exists(png)) << c.image;
    EXPECT_NE(r.err.find("the slice image cannot be shown: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  }
}

TEST(Cli, TheWindowsCodeLeavesNothingInTheUsersDataDirectory) {
  // `screenshot` runs the window, whose recovery/ folder was made at start (an empty
  // NeedleLab/NeedleLab/recovery in the user's data directory after every test run).
  ScratchDir dir("needlelab_cli_xdg");
  const std::string data_home = dir / "data";
  std::filesystem::create_directories(data_home);
  const CliRun r =
      exeWithErr("screenshot --size 400x300 --phantom " + std::string(NEEDLELAB_DEFAULT_PHANTOM) +
                     " --out " + (dir / "x.png"),
                 "XDG_DATA_HOME=" + data_home);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> made;
  for (const auto& e : std::filesystem::recursive_directory_iterator(data_home))
    made.push_back(e.path().string());
  EXPECT_TRUE(made.empty()) << made.front();
}

TEST(Cli, AScreenshotOfAMegabyteOfUnbrokenNotesFinishes) {
  // One 1 MB token used to take Qt's text layout more than 100 s (0.25 MB: 10 s); the dock
  // shows a bounded part of it, with breaks. No time is asserted: ctest's timeout is the bound.
  ScratchDir dir("needlelab_cli_token");
  const std::string notes = dir / "notes.txt";
  std::ofstream(notes) << std::string(1000000, 'x');
  const std::string session = dir / "s.nlsession";
  ASSERT_EQ(cli({"session", "--out", session, "--notes", notes}).status, 0);
  EXPECT_EQ(loadSession(session).notes.size(), 1000000u);  // kept whole
  const CliRun r = exeWithErr("screenshot --session " + session + " --out " + (dir / "x.png"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace needlelab

namespace needlelab {
namespace {

/// A PNG's width and height (IHDR) and its pixels per metre (pHYs, 0 without one).
struct PngHeader {
  unsigned width = 0, height = 0, per_metre = 0;
};
PngHeader pngHeader(const std::string& bytes) {
  PngHeader h;
  const auto be32 = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(bytes[at])) << 24) | (unsigned(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(bytes[at + 2])) << 8) | unsigned(static_cast<unsigned char>(bytes[at + 3]));
  };
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return h;
  h.width = be32(16);
  h.height = be32(20);
  if (const std::size_t p = bytes.find("pHYs"); p != std::string::npos) h.per_metre = be32(p + 4);
  return h;
}

// `needlelab plot`: the window's charts of a study's run files, as figures sized on paper.
TEST(CliPlot, DrawsAStudysRunsAsAFigureOfTheSizeAskedFor) {
  ScratchDir dir("needlelab_cli_plot");
  ASSERT_EQ(exe("study --quiet --targets 9 --tasks point --controllers data,mech+50 --out " + dir / "s").status, 0);
  const std::string a = dir / "s/runs/9_point_data.csv", b = dir / "s/runs/9_point_mech+50.csv";
  // 180 × 120 mm at 300 DPI: 2126 × 1417 pixels (to the figure's half-point grid), 11811 px/m.
  CliRun r = exeWithErr("plot " + a + " " + b + " --size 180x120mm --dpi 300 --font-pt 8 --out " + dir / "tip.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("plot written to " + dir / "tip.png" + " (179.9 x 119.9 mm, "), std::string::npos) << r.out;
  const PngHeader png = pngHeader(bytesOf(dir / "tip.png"));
  EXPECT_NEAR(png.width, 180 / 25.4 * 300, 2.0);
  EXPECT_NEAR(png.height, 120 / 25.4 * 300, 2.0);
  EXPECT_NEAR(png.per_metre, 300 / 0.0254, 1.0);
  // An SVG carries the size on paper, transparent when asked, with no stroke that depends on
  // the viewer's support of non-scaling strokes.
  r = exeWithErr("plot " + a + " " + b + " --chart inputs --size 180x120mm --transparent --out " + dir / "in.svg");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = bytesOf(dir / "in.svg");
  EXPECT_NE(svg.find("width=\"179.9"), std::string::npos) << svg.substr(0, 300);
  EXPECT_EQ(svg.find("non-scaling-stroke"), std::string::npos);
  EXPECT_EQ(svg.find("fill=\"#efefef\""), std::string::npos);  // the window's grey
  EXPECT_EQ(svg.find("fill=\"#ffffff\""), std::string::npos);  // no white background
  EXPECT_NE(svg.find("mechanics +50 %: template"), std::string::npos);  // the legend, whole
  // A PDF page of the figure's size (510 × 340 pt).
  ASSERT_EQ(exe("plot " + a + " --chart cond --size 180x120mm --out " + dir / "c.pdf").status, 0);
  const std::string pdf = bytesOf(dir / "c.pdf");
  EXPECT_NE(pdf.find("/MediaBox [0 0 510.000000 340.000000]"), std::string::npos) << pdf.substr(0, 400);
}

TEST(CliPlot, RefusesWhatItCannotDrawNamingTheOptionOrFile) {
  ScratchDir dir("needlelab_cli_plot_refusals");
  ASSERT_EQ(exe("study --quiet --targets 9 --tasks point --controllers data --out " + dir / "s").status, 0);
  const std::string a = dir / "s/runs/9_point_data.csv";
  const auto refused = [&](const std::string& args, const std::string& words) {
    const CliRun r = exeWithErr("plot " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
  };
  refused(a + " --out " + dir / "x.png --size '180 by 120'", "--size: size '180 by 120'");
  refused(a + " --out " + dir / "x.png --chart pie", "--chart: unknown chart 'pie' (accepted: tip, inputs, error, conditioning, limits, cond)");
  refused(a + " --out " + dir / "x.png --font-pt 60", "--font-pt: font size 60 pt: must be in 4–36");
  refused(a + " --out " + dir / "x.png --dpi 5", "--dpi: resolution 5 DPI: must be in 36–1200");
  refused(a + " --out " + dir / "x.png --size 1000x1000mm --dpi 1200", "pixels: too large for one image (at most 16384 a side");
  refused(a + " --out " + dir / "x.bmp", "--out");
  refused(a + " --out " + a, "--out");  // never over its input
  std::ofstream(dir / "bad.csv") << "step,x_tip_mm\n0,1\n";
  refused(dir / "bad.csv --out " + dir / "x.png", dir / "bad.csv" + ":1: no column 'y_tip_mm'");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace needlelab
