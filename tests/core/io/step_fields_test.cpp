// The step table (control/step_fields.h) against StepRecord and against each file that
// iterates it: a field of StepRecord without its row, or a row a consumer drops, fails here.

#include "control/step_fields.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/session_file.h"
#include "io/study_files.h"
#include "support/field_count.h"
#include "support/fixtures.h"

namespace needlelab {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::size_t components(const StepField& f) {
  return std::visit(
      [](auto m) -> std::size_t {
        using T = std::remove_cvref_t<decltype(StepRecord{}.*m)>;
        if constexpr (std::is_same_v<T, Eigen::Vector3d>) return 3;
        if constexpr (std::is_same_v<T, Eigen::Matrix3d>) return 9;
        return 1;
      },
      f.member);
}

/// The CSV cells of a field as the test expects them (precision 10, flags as 1/0).
std::vector<std::string> expectedCells(const StepRecord& st, const StepField& f) {
  std::vector<std::string> out;
  const auto add = [&](auto v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    out.push_back(s.str());
  };
  std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(st.*m)>;
        if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Matrix3d>) {
          for (int r = 0; r < (st.*m).rows(); ++r) {
            for (int c = 0; c < (st.*m).cols(); ++c) add((st.*m)(r, c));
          }
        } else if constexpr (std::is_same_v<T, StopReason>) {
          add(stopReasonName(st.*m));
        } else if constexpr (std::is_same_v<T, bool>) {
          add(st.*m ? 1 : 0);
        } else {
          add(st.*m);
        }
      },
      f.member);
  return out;
}

TEST(StepFields, TheTableHoldsEveryFieldOfStepRecordOnce) {
  const auto fields = stepRecordFields();
  EXPECT_EQ(fields.size() + std::size(kStructuredStepFields), testing::fieldCount<StepRecord>())
      << "a field of StepRecord has no row in stepRecordFields() (control/step_fields.cpp) and is not "
         "one of kStructuredStepFields";
  std::set<std::string> keys, columns;
  for (const char* k : kStructuredStepFields) EXPECT_TRUE(keys.insert(k).second) << k;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const StepField& f = fields[i];
    EXPECT_TRUE(keys.insert(f.key).second) << f.key;
    EXPECT_GT(std::strlen(f.label), 0u) << f.key;
    EXPECT_GT(std::strlen(f.help), 0u) << f.key;
    for (std::size_t k = 0; k < i; ++k) EXPECT_FALSE(fields[k].member == f.member) << f.key;
    if (f.columns == StepColumns::kNone) {
      EXPECT_STREQ(f.csv, "") << f.key;
    } else {
      const std::vector<std::string> names = split(f.csv);
      EXPECT_EQ(names.size(), components(f)) << f.key << ": one CSV column per component";
      for (const std::string& n : names) EXPECT_TRUE(columns.insert(n).second) << n;
    }
  }
}

TEST(StepFields, TheFixtureGivesEveryFieldAValueOfItsOwn) {
  // What the round trips below rely on: no field at its default.
  const StepRecord defaults;
  const StepRecord st = testing::everyFieldStep(2);
  for (const StepField& f : stepRecordFields()) {
    std::visit([&](auto m) { EXPECT_FALSE(st.*m == defaults.*m) << f.key; }, f.member);
  }
}

TEST(StepFields, EveryRowRoundTripsThroughTheSessionFile) {
  const Session s = testing::everyFieldSession();
  const std::string text = sessionToJson(s);
  const nlohmann::json step = nlohmann::json::parse(text)["runs"][0]["steps"][0];
  std::set<std::string> written;
  for (auto it = step.begin(); it != step.end(); ++it) written.insert(it.key());
  std::set<std::string> keys;
  for (const StepField& f : stepRecordFields()) keys.insert(f.key);
  keys.insert(std::begin(kStructuredStepFields), std::end(kStructuredStepFields));
  EXPECT_EQ(written, keys);
  const Session back = parseSession(text, "roundtrip");
  for (std::size_t n = 0; n < s.runs[0].steps.size(); ++n) {  // the structured fields, by hand
    EXPECT_EQ(back.runs[0].steps[n].motion, s.runs[0].steps[n].motion) << n;
    EXPECT_EQ(back.runs[0].steps[n].predicted, s.runs[0].steps[n].predicted) << n;
  }
  ASSERT_EQ(back.runs.size(), 1u);
  ASSERT_EQ(back.runs[0].steps.size(), s.runs[0].steps.size());
  for (std::size_t n = 0; n < s.runs[0].steps.size(); ++n) {
    for (const StepField& f : stepRecordFields()) {
      std::visit(
          [&](auto m) {
            EXPECT_TRUE(back.runs[0].steps[n].*m == s.runs[0].steps[n].*m)
                << "step " << n << ": " << f.key;
          },
          f.member);
    }
  }
}

TEST(StepFields, AFieldKeptWhenSetIsLeftOutAtItsDefault) {
  Session s = testing::everyFieldSession();
  for (StepRecord& st : s.runs[0].steps) st.message.clear();
  const nlohmann::json step = nlohmann::json::parse(sessionToJson(s))["runs"][0]["steps"][0];
  EXPECT_FALSE(step.contains("message"));
  EXPECT_TRUE(step.contains("err_mm"));
}

TEST(StepFields, AStepMissingARequiredFieldIsRefusedNamingIt) {
  for (const StepField& f : stepRecordFields()) {
    if (f.in_file != StepInFile::kRequired) continue;
    nlohmann::json doc = nlohmann::json::parse(sessionToJson(testing::everyFieldSession()));
    doc["runs"][0]["steps"][1].erase(f.key);
    try {
      (void)parseSession(doc.dump(), "s.json");
      ADD_FAILURE() << f.key << " is required but a step without it was read";
    } catch (const SessionError& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("s.json: runs[0].steps[1].") + f.key + ": missing field");
    }
  }
}

TEST(StepFields, EveryCsvColumnCarriesItsField) {
  RunResult r;
  r.settings.base_budget_mm = 5.0;  // the general law: its columns are written
  r.settings.inputs = "insert,base,template,bevel";  // the bevel's columns too (issue 28)
  r.settings.filter = "kalman";                     // the filter's (issue 27)
  r.settings.target_sensor = "ultrasound:1";         // and the target sensor's
  ASSERT_TRUE(usesGeneralLaw(r.settings));
  r.initial_inputs = Inputs(-150.0, 0.5, 0.25);
  r.history = {testing::everyFieldStep(0), testing::everyFieldStep(1)};
  r.history[1].condition = 4.5;
  ASSERT_TRUE(r.history[0].measured);
  ASSERT_FALSE(r.history[1].measured);
  const std::vector<std::string> rows = lines(runStepsCsv(r, true));
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string> header = split(rows[0]);
  ASSERT_EQ(header.front(), "step");
  const std::vector<std::string> start = split(rows[1]), seen = split(rows[2]),
                                 unseen = split(rows[3]);
  EXPECT_EQ(start[0], "0");
  EXPECT_EQ(seen[0], "1");
  EXPECT_EQ(unseen[0], "2");
  std::size_t col = 1;
  for (const StepField& f : stepRecordFields()) {
    if (f.columns == StepColumns::kNone) continue;
    if (std::string(f.key) == "stop") {
      // A moving tissue's column pairs (a structured field) come just before the stop column,
      // a supported layer's force_n after its pair.
      for (const LayerShift& m : r.history[0].motion) {
        ASSERT_LT(col + 1, header.size());
        EXPECT_EQ(header[col], m.layer + "_lateral_mm");
        EXPECT_EQ(header[col + 1], m.layer + "_axial_mm");
        EXPECT_EQ(std::stod(seen[col]), m.lateral_mm);
        EXPECT_EQ(std::stod(seen[col + 1]), m.axial_mm);
        EXPECT_EQ(start[col], "");
        col += 2;
        if (m.force_n) {  // a supported layer's force, after its pair
          EXPECT_EQ(header[col], m.layer + "_force_n");
          EXPECT_EQ(std::stod(seen[col]), *m.force_n);
          EXPECT_EQ(start[col], "");
          col += 1;
        }
      }
    }
    const std::vector<std::string> names = split(f.csv);
    const std::vector<std::string> want = expectedCells(r.history[0], f);
    const std::vector<std::string> want_unseen = expectedCells(r.history[1], f);
    for (std::size_t c = 0; c < names.size(); ++c, ++col) {
      ASSERT_LT(col, header.size()) << f.key;
      EXPECT_EQ(header[col], names[c]) << f.key;
      EXPECT_EQ(seen[col], want[c]) << f.key << " " << names[c];
      if (f.columns == StepColumns::kMeasured) {
        EXPECT_EQ(unseen[col], "") << names[c] << ": not measured";
      } else {
        EXPECT_EQ(unseen[col], want_unseen[c]) << names[c];
      }
      if (!f.at_start) {
        EXPECT_EQ(start[col], "") << names[c];
      }
    }
  }
  EXPECT_EQ(col, header.size());
  // Without estimates and for the paper's law, their columns are left out.
  const std::vector<std::string> plain = split(lines(runStepsCsv(RunResult{}, false))[0]);
  const std::set<std::string> plain_columns(plain.begin(), plain.end());
  for (const StepField& f : stepRecordFields()) {
    if (f.columns == StepColumns::kNone) continue;
    EXPECT_EQ(plain_columns.count(split(f.csv)[0]), f.columns == StepColumns::kAlways ? 1u : 0u)
        << f.key;
  }
}

TEST(StepFields, ABevelFieldOutOfItsRangeIsRefusedNamingIt) {
  const std::pair<const char*, nlohmann::json> bad[] = {
      {"bevel_fraction", 1.5}, {"bevel_orientation", 0}, {"bevel_flips", -1}};
  for (const auto& [key, value] : bad) {
    nlohmann::json doc = nlohmann::json::parse(sessionToJson(testing::everyFieldSession()));
    doc["runs"][0]["steps"][1][key] = value;
    try {
      (void)parseSession(doc.dump(), "s.json");
      ADD_FAILURE() << key << " = " << value << " was read";
    } catch (const SessionError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("runs[0].steps[1].") + key), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace needlelab
