// The answer contract (issue "Speed and scale"): the default study agrees with its golden
// copy, made once from main at 2c0acb5 (tests/golden/README.md), within the solver's own
// tolerance. Same runs, same step counts, stop reasons and reached flags; every number within
// relative 1e-6 or absolute 1e-9 of the golden one. A change that moves an answer further is
// a model change and needs its own reason.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"

namespace needlelab {
namespace {

namespace fs = std::filesystem;

/// The contract's bounds, and the columns that need others (none today).
constexpr double kRelativeTolerance = 1e-6;
constexpr double kAbsoluteTolerance = 1e-9;
/// Columns compared exactly, whatever their text: which run, how it ended, how many steps.
const char* const kExactColumns[] = {"target", "task",        "controller", "success",
                                     "steps",  "stop_reason", "stop",       "step"};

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

bool close(double golden, double now) {
  if (std::isnan(golden) || std::isnan(now)) return std::isnan(golden) && std::isnan(now);
  const double diff = std::abs(golden - now);
  return diff <= kAbsoluteTolerance || diff <= kRelativeTolerance * std::abs(golden);
}

/// Compares a CSV with its golden copy; returns the differences, at most `limit` of them.
std::vector<std::string> differences(const fs::path& golden_file, const fs::path& file,
                                     std::size_t limit = 10) {
  std::vector<std::string> out;
  const auto golden = readCsv(golden_file), now = readCsv(file);
  const std::string name = golden_file.filename().string();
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
      const bool exact = std::find(std::begin(kExactColumns), std::end(kExactColumns), header[c]) !=
                         std::end(kExactColumns);
      bool same = !exact;
      if (same) {
        const Tokens tg = tokensOf(g), tn = tokensOf(n);
        same = tg.text == tn.text && tg.numbers.size() == tn.numbers.size();
        for (std::size_t k = 0; same && k < tg.numbers.size(); ++k)
          same = close(tg.numbers[k], tn.numbers[k]);
      }
      if (!same) {
        out.push_back(name + ":" + std::to_string(r + 1) + ": " + header[c] + " " + n +
                      " against the golden " + g);
      }
    }
  }
  return out;
}

TEST(Golden, TheDefaultStudyAgreesWithItsGoldenCopy) {
  const fs::path golden = NEEDLELAB_GOLDEN_DIR "/default_study";
  ASSERT_TRUE(fs::is_regular_file(golden / "summary.csv")) << golden;
  const fs::path out =
      fs::temp_directory_path() / ("needlelab_golden_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::ostringstream sout, serr;
  ASSERT_EQ(cli::run({"study", "--quiet", "--out", out.string()}, sout, serr), cli::kExitOk)
      << serr.str();
  // The same runs: every golden run file is there and no other.
  std::vector<std::string> golden_runs, runs;
  for (const auto& e : fs::directory_iterator(golden / "runs"))
    golden_runs.push_back(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    if (e.path().extension() == ".csv") runs.push_back(e.path().filename().string());
  }
  std::sort(golden_runs.begin(), golden_runs.end());
  std::sort(runs.begin(), runs.end());
  EXPECT_EQ(golden_runs.size(), 96u);
  ASSERT_EQ(runs, golden_runs);
  std::vector<std::string> all = differences(golden / "summary.csv", out / "summary.csv");
  for (const std::string& run : golden_runs) {
    const std::vector<std::string> d = differences(golden / "runs" / run, out / "runs" / run);
    all.insert(all.end(), d.begin(), d.end());
  }
  std::string report;
  for (std::size_t i = 0; i < std::min<std::size_t>(all.size(), 30); ++i) report += all[i] + "\n";
  EXPECT_TRUE(all.empty()) << all.size() << " differences from the golden study, the first:\n"
                           << report;
  fs::remove_all(out);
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
  fs::remove_all(dir);
}

}  // namespace
}  // namespace needlelab
