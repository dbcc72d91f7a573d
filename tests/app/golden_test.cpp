// The answer contract (issue "Speed and scale"): the default study agrees with its golden
// copy, made once from main at 2c0acb5 (tests/golden/README.md), within the solver's own
// freedom. Same runs, same step counts, stop reasons and reached flags; every number within
// its column's bound of the golden one (relative 1e-6 or absolute 1e-9 unless kColumnBounds
// says otherwise, and why). A change that moves an answer further is a model change and needs
// its own reason.
//
// Why columns have bounds of their own: Newton stops at ‖R‖∞ ≤ 1e-8 N, which leaves the tip
// free by ~1e-7 mm (the needle in soft tissue yields ~20 mm/N there), and the closed loop
// amplifies that: the Broyden secants divide tip differences by 0.1-mm moves, and a step bound
// met to rounding takes one branch or the other. Measured: the same code with a 100× tighter
// tolerance (a more accurate answer) moves y_base by up to 1.2e-3 mm, the summary's p_template
// by 7e-4 relative and final_err_mm by 9e-6 mm from the golden copy (tests/golden/README.md has
// the table). The bounds are 6-80× that freedom and 17-3500× below what a 1 % change of the
// bevel offset moves (TheContractCatchesAOnePercentModelChange).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"

namespace needlelab {
namespace {

namespace fs = std::filesystem;

/// The contract's default bounds.
constexpr double kRelativeTolerance = 1e-6;
constexpr double kAbsoluteTolerance = 1e-9;

/// Columns that need other bounds: a number passes within abs + rel·|golden|. `why` gives the
/// larger of the two differences from the golden copy measured in tests/golden/README.md (the
/// same code solved 100× tighter; one solve per sub-step).
struct ColumnBound {
  const char* column;
  double abs;
  double rel;
  const char* why;  ///< The freedom measured (tighter solve against golden), and its source.
};
const ColumnBound kColumnBounds[] = {
    {"y_entry_mm", 1e-5, 0.0, "1.0e-6 mm: the straight insertion's tip, solved to 1e-8 N"},
    {"y_d_mm", 1e-5, 0.0, "1.0e-6 mm: the path starts at y_entry_mm"},
    {"k_d", 1e-6, 0.0, "1.4e-8: the path's slope, from y_entry_mm"},
    {"y_tip_mm", 1e-2, 0.0, "8.9e-4 mm: the closed loop's amplification of the solve's 1e-7 mm"},
    {"y_base_mm", 2e-2, 0.0, "3.3e-3 mm: the inputs that steer that tip"},
    {"y_template_mm", 2e-2, 0.0, "1.4e-3 mm: likewise"},
    {"dy_base_mm", 2e-2, 0.0, "2.5e-3 mm: the steps, from Broyden secants over 0.1-mm moves"},
    {"dy_template_mm", 2e-2, 0.0, "1.3e-3 mm: likewise"},
    {"err_mm", 1e-3, 0.0, "4.7e-5 mm"},
    {"final_err_mm", 1e-4, 0.0, "1.1e-5 mm"},
    {"k_tip", 1e-3, 0.0, "2.7e-5"},
    {"min_stretch", 2e-4, 0.0, "1.5e-5"},
    {"jacobian_condition", 0.0, 1e-2, "1.1e-3 relative: cond of the estimated J"},
    {"p_base", 1e-2, 1e-3, "2.5e-4 (2.3e-5 relative): the inputs' path length"},
    {"p_template", 0.0, 5e-3, "8.5e-4 relative: likewise"},
};
/// Columns not compared, and why.
const char* const kUncomparedColumns[] = {
    // Set when the insertion step meets its bound: where the law's step equals the bound to
    // rounding it flips either way; dx_base_mm, which it decides, is compared.
    "insertion_clipped",
};
/// Runs whose trajectory is not compared (their step count, stop and summary row are), and why.
const char* const kChaoticRuns[] = {
    // data-raw's lateral steps as computed from an ill-conditioned Broyden estimate (cond J up
    // to 85): a 100× tighter solve moves its y_base by 0.32 mm mid-run; it reaches the goal at
    // the same step all the same.
    "8_point_data-raw.csv",
};
/// Columns compared exactly, whatever their text: which run, how it ended, how many steps.
const char* const kExactColumns[] = {"target", "task",        "controller", "success",
                                     "steps",  "stop_reason", "stop",       "step"};

template <class T>
bool listed(const T& list, const std::string& name) {
  return std::any_of(std::begin(list), std::end(list), [&](const char* s) { return name == s; });
}

/// One CSV row's cells (quoted cells may hold commas).
std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

std::vector<std::vector<std::string>> readCsv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(cellsOf(line));
  return rows;
}

/// A cell split into numbers and the text between them ("stretch 0.09 at x = 41.5 mm").
struct Tokens {
  std::vector<double> numbers;
  std::string text;  ///< With every number replaced by '#'.
};
Tokens tokensOf(const std::string& cell) {
  Tokens t;
  std::size_t i = 0;
  while (i < cell.size()) {
    const char c = cell[i];
    const bool starts_number =
        std::isdigit(static_cast<unsigned char>(c)) ||
        ((c == '-' || c == '.') && i + 1 < cell.size() &&
         (std::isdigit(static_cast<unsigned char>(cell[i + 1])) || cell[i + 1] == '.'));
    if (starts_number) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str() + i, &end);
      const std::size_t used = static_cast<std::size_t>(end - (cell.c_str() + i));
      if (used > 0) {
        t.numbers.push_back(v);
        t.text += '#';
        i += used;
        continue;
      }
    }
    t.text += c;
    ++i;
  }
  return t;
}

bool close(const std::string& column, double golden, double now) {
  if (std::isnan(golden) || std::isnan(now)) return std::isnan(golden) && std::isnan(now);
  const double diff = std::abs(golden - now);
  if (diff <= kAbsoluteTolerance || diff <= kRelativeTolerance * std::abs(golden)) return true;
  for (const ColumnBound& b : kColumnBounds) {
    if (column == b.column) return diff <= b.abs + b.rel * std::abs(golden);
  }
  return false;
}

/// Compares a CSV with its golden copy; returns the differences, at most `limit` of them.
std::vector<std::string> differences(const fs::path& golden_file, const fs::path& file,
                                     std::size_t limit = 10) {
  std::vector<std::string> out;
  const auto golden = readCsv(golden_file), now = readCsv(file);
  const std::string name = golden_file.filename().string();
  const bool chaotic = listed(kChaoticRuns, name);
  if (golden.empty() || now.empty() || golden.front() != now.front()) {
    return {name + ": the header differs"};
  }
  if (golden.size() != now.size()) {
    return {name + ": " + std::to_string(now.size() - 1) + " rows against the golden " +
            std::to_string(golden.size() - 1) + " (a run took a different number of steps)"};
  }
  const std::vector<std::string>& header = golden.front();
  for (std::size_t r = 1; r < golden.size() && out.size() < limit; ++r) {
    if (golden[r].size() != now[r].size()) {
      out.push_back(name + ":" + std::to_string(r + 1) + ": another number of cells");
      continue;
    }
    for (std::size_t c = 0; c < header.size(); ++c) {
      const std::string& g = golden[r][c];
      const std::string& n = now[r][c];
      if (g == n) continue;
      const bool exact = listed(kExactColumns, header[c]);
      if (!exact && (chaotic || listed(kUncomparedColumns, header[c]))) continue;
      bool same = !exact;
      if (same) {
        const Tokens tg = tokensOf(g), tn = tokensOf(n);
        same = tg.text == tn.text && tg.numbers.size() == tn.numbers.size();
        for (std::size_t k = 0; same && k < tg.numbers.size(); ++k)
          same = close(header[c], tg.numbers[k], tn.numbers[k]);
      }
      if (!same) {
        out.push_back(name + ":" + std::to_string(r + 1) + ": " + header[c] + " " + n +
                      " against the golden " + g);
      }
    }
  }
  return out;
}

/// Runs the default study (on `phantom`, default the bundled one) and returns its
/// differences from the golden copy.
std::vector<std::string> studyDifferences(const std::string& phantom = {}) {
  const fs::path golden = NEEDLELAB_GOLDEN_DIR "/default_study";
  if (!fs::is_regular_file(golden / "summary.csv")) return {"no golden copy at " + golden.string()};
  const fs::path out =
      fs::temp_directory_path() / ("needlelab_golden_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::vector<std::string> args = {"study", "--quiet", "--out", out.string()};
  if (!phantom.empty()) args.insert(args.end(), {"--phantom", phantom});
  std::ostringstream sout, serr;
  if (cli::run(args, sout, serr) != cli::kExitOk) return {"the study failed: " + serr.str()};
  // The same runs: every golden run file is there and no other.
  std::vector<std::string> golden_runs, runs;
  for (const auto& e : fs::directory_iterator(golden / "runs"))
    golden_runs.push_back(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    if (e.path().extension() == ".csv") runs.push_back(e.path().filename().string());
  }
  std::sort(golden_runs.begin(), golden_runs.end());
  std::sort(runs.begin(), runs.end());
  if (golden_runs.size() != 96u || runs != golden_runs) return {"not the golden study's 96 runs"};
  std::vector<std::string> all = differences(golden / "summary.csv", out / "summary.csv");
  for (const std::string& run : golden_runs) {
    const std::vector<std::string> d = differences(golden / "runs" / run, out / "runs" / run);
    all.insert(all.end(), d.begin(), d.end());
  }
  fs::remove_all(out);
  return all;
}

std::string firstOf(const std::vector<std::string>& all) {
  std::string report;
  for (std::size_t i = 0; i < std::min<std::size_t>(all.size(), 30); ++i) report += all[i] + "\n";
  return report;
}

/// The bundled phantom with `edit` applied to its text, written beside the test's files.
std::string editedPhantom(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(NEEDLELAB_DEFAULT_PHANTOM);
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  const std::size_t at = json.find(from);
  if (at == std::string::npos) return {};
  json.replace(at, from.size(), to);
  const fs::path file = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << json;
  return file.string();
}

TEST(Golden, TheDefaultStudyAgreesWithItsGoldenCopy) {
  const std::vector<std::string> all = studyDifferences();
  EXPECT_TRUE(all.empty()) << all.size() << " differences from the golden study, the first:\n"
                           << firstOf(all);
}

// solver.solve_each_new_point restores MODEL.md §5's sub-stepping (each sub-step solved again
// after its new contact point), solver.probes_from_plant_state §7's probes (each from the
// plant's state), solver.tangent_every_iteration §6's Newton (a fresh tangent each
// iteration), solver.every_node_unknown §6's unknowns (every node's dofs): the golden copy's
// path, so its very bytes. (The banded factorisation's kept
// prefix is the same bits, so it needs no switch.)
TEST(Golden, TheSpecsOwnPathGivesTheGoldenCopyByteForByte) {
  const std::string phantom =
      editedPhantom("needlelab_golden_each_", "{",
                    "{\"solver\": {\"solve_each_new_point\": true, \"probes_from_plant_state\": true, "
                    "\"tangent_every_iteration\": true, \"every_node_unknown\": true},");
  ASSERT_FALSE(phantom.empty());
  const fs::path golden = NEEDLELAB_GOLDEN_DIR "/default_study";
  const fs::path out = fs::temp_directory_path() / ("needlelab_golden_each_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::ostringstream sout, serr;
  ASSERT_EQ(cli::run({"study", "--quiet", "--phantom", phantom, "--out", out.string()}, sout, serr),
            cli::kExitOk)
      << serr.str();
  auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int files = 0;
  EXPECT_EQ(bytes(out / "summary.csv"), bytes(golden / "summary.csv"));
  for (const auto& e : fs::directory_iterator(golden / "runs")) {
    EXPECT_EQ(bytes(out / "runs" / e.path().filename()), bytes(e.path())) << e.path().filename();
    ++files;
  }
  EXPECT_EQ(files, 96);
  fs::remove_all(out);
  fs::remove(phantom);
}

// The contract's bounds hold the solver's own freedom: the default study solved 100× tighter
// (‖R‖∞ ≤ 1e-10 N, a more accurate answer) agrees with the golden copy.
TEST(Golden, TheContractAdmitsAHundredTimesTighterSolve) {
  const std::string phantom = editedPhantom("needlelab_golden_tight_", "{", "{\"solver\": {\"residual_tol\": 1e-10},");
  ASSERT_FALSE(phantom.empty());
  const std::vector<std::string> all = studyDifferences(phantom);
  EXPECT_TRUE(all.empty()) << all.size() << " differences from the golden study, the first:\n"
                           << firstOf(all);
  fs::remove(phantom);
}

// ... and no more: a 1 % change of the bevel offset (a model change) breaks them, in the
// summary and in the runs.
TEST(Golden, TheContractCatchesAOnePercentModelChange) {
  const std::string phantom =
      editedPhantom("needlelab_golden_bevel_", "\"offset_mm\": -0.3,", "\"offset_mm\": -0.303,");
  ASSERT_FALSE(phantom.empty());
  const std::vector<std::string> all = studyDifferences(phantom);
  const auto in_summary = std::count_if(all.begin(), all.end(), [](const std::string& d) {
    return d.rfind("summary.csv:", 0) == 0;
  });
  EXPECT_GT(in_summary, 0) << firstOf(all);
  EXPECT_GT(all.size() - in_summary, 100u) << firstOf(all);
  fs::remove(phantom);
}

// The comparison itself can fail: a number moved beyond the bound, a stop reason, a step count.
TEST(Golden, TheComparisonCatchesWhatTheContractForbids) {
  const fs::path dir =
      fs::temp_directory_path() / ("needlelab_golden_self_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name) << text;
  };
  write("g.csv", "step,x_mm,stop,message\n0,1.0,running,\"stretch 0.5 at x = 2\"\n");
  write("same.csv", "step,x_mm,stop,message\n0,1.0000004,running,\"stretch 0.5000001 at x = 2\"\n");
  write("far.csv", "step,x_mm,stop,message\n0,1.00001,running,\"stretch 0.5 at x = 2\"\n");
  write("stop.csv", "step,x_mm,stop,message\n0,1.0,goal,\"stretch 0.5 at x = 2\"\n");
  write("rows.csv", "step,x_mm,stop,message\n0,1.0,running,\"\"\n1,1.0,running,\"\"\n");
  write("text.csv", "step,x_mm,stop,message\n0,1.0,running,\"stretch 0.5 at y = 2\"\n");
  EXPECT_TRUE(differences(dir / "g.csv", dir / "same.csv").empty());
  EXPECT_EQ(differences(dir / "g.csv", dir / "far.csv").size(), 1u);
  EXPECT_EQ(differences(dir / "g.csv", dir / "stop.csv").size(), 1u);
  EXPECT_EQ(differences(dir / "g.csv", dir / "rows.csv").size(), 1u);
  EXPECT_EQ(differences(dir / "g.csv", dir / "text.csv").size(), 1u);
  // Columns with bounds of their own: within passes, beyond fails; an uncompared flag passes.
  write("b.csv", "step,y_tip_mm,insertion_clipped,stop\n0,1.0,0,running\n");
  write("b_in.csv", "step,y_tip_mm,insertion_clipped,stop\n0,1.009,1,running\n");
  write("b_out.csv", "step,y_tip_mm,insertion_clipped,stop\n0,1.011,0,running\n");
  EXPECT_TRUE(differences(dir / "b.csv", dir / "b_in.csv").empty());
  EXPECT_EQ(differences(dir / "b.csv", dir / "b_out.csv").size(), 1u);
  // A run whose trajectory is not compared still has its steps and stop compared.
  fs::create_directories(dir / "g" / "n");
  const char* chaotic = "8_point_data-raw.csv";
  std::ofstream(dir / "g" / chaotic) << "step,y_tip_mm,stop\n0,1.0,running\n1,1.0,goal\n";
  std::ofstream(dir / "g" / "n" / chaotic) << "step,y_tip_mm,stop\n0,1.5,running\n1,1.0,running\n";
  EXPECT_EQ(differences(dir / "g" / chaotic, dir / "g" / "n" / chaotic).size(), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace needlelab
