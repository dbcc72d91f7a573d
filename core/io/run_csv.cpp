#include "io/run_csv.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <variant>

#include "control/step_fields.h"
#include "control/task.h"
#include "io/atomic_file.h"
#include "io/measurements_csv.h"
#include "io/numbers.h"

namespace needlelab {

namespace {

/// The CSV's cells of one line (NeedleLab writes no quoted cell but a failure message's).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

/// A number as the step CSV writes it: a decimal, or inf/-inf/nan (cond(J) may be infinite).
std::optional<double> number(const std::string& text) {
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  if (text == "nan" || text == "-nan") return std::numeric_limits<double>::quiet_NaN();
  return parseDecimal(text);
}

std::vector<std::string> splitNames(const char* csv) {
  std::vector<std::string> out;
  std::stringstream ss(csv);
  for (std::string name; std::getline(ss, name, ',');) out.push_back(name);
  return out;
}

/// The sidecar's label for people: "target 9 · point · data-driven, regulated".
std::string sidecarLabel(const nlohmann::json& meta, RunTrace* run) {
  std::string label;
  if (meta.contains("target") && meta["target"].contains("id") && meta["target"]["id"].is_number_integer()) {
    run->target_id = meta["target"]["id"].get<int>();
    label = "target " + std::to_string(run->target_id);
  }
  if (meta.contains("task") && meta["task"].is_string()) {
    if (auto t = taskFromName(meta["task"].get<std::string>())) run->task = *t;
    label += (label.empty() ? "" : " · ") + meta["task"].get<std::string>();
  }
  if (meta.contains("controller") && meta["controller"].is_object()) {
    const nlohmann::json& c = meta["controller"];
    const char* key = c.contains("for_people") && c["for_people"].is_string() ? "for_people" : "name";
    if (c.contains(key) && c[key].is_string()) label += (label.empty() ? "" : " · ") + c[key].get<std::string>();
  }
  return label;
}

}  // namespace

RunFile readRunFile(const std::filesystem::path& csv) {
  const std::string source = csv.string();
  const std::string text = normalizedCsvText(readFile(csv, kMaxCsvBytes));
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) -> void {
    throw std::runtime_error(source + ":" + std::to_string(line_no) + ": " + what);
  };
  // The header: each name's column.
  if (!std::getline(in, line)) {
    line_no = 1;
    fail("empty file: not a NeedleLab run CSV (its header starts with step,x_tip_mm,…)");
  }
  ++line_no;
  const std::vector<std::string> header = cells(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (!column.emplace(header[i], i).second) fail("column '" + header[i] + "' appears twice");
  }
  for (const char* needed : {"step", "x_tip_mm", "y_tip_mm", "k_tip", "x_base_mm", "y_base_mm", "y_template_mm"}) {
    if (!column.count(needed)) {
      fail(std::string("no column '") + needed + "': not a NeedleLab run CSV (a study's runs/*.csv or File → Export run)");
    }
  }
  // The table's fields this file has (all of a field's columns, or none).
  struct Present {
    const StepField* field;
    std::vector<std::size_t> columns;
  };
  std::vector<Present> present;
  for (const StepField& f : stepRecordFields()) {
    if (f.columns == StepColumns::kNone) continue;
    Present p{&f, {}};
    for (const std::string& name : splitNames(f.csv)) {
      if (auto it = column.find(name); it != column.end()) p.columns.push_back(it->second);
    }
    if (p.columns.empty()) continue;
    if (p.columns.size() != splitNames(f.csv).size()) fail(std::string("the columns ") + f.csv + " come together; some are missing");
    present.push_back(std::move(p));
  }
  const bool has_estimates = column.count("x_est_mm") > 0;
  // A moving tissue's columns: <layer>_lateral_mm, <layer>_axial_mm [, <layer>_force_n].
  struct Motion {
    std::string layer;
    std::size_t lateral, axial;
    std::optional<std::size_t> force;
  };
  std::vector<Motion> motion;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string_view h = header[i];
    constexpr std::string_view kLateral = "_lateral_mm";
    if (h.size() <= kLateral.size() || h.substr(h.size() - kLateral.size()) != kLateral) continue;
    const std::string layer(h.substr(0, h.size() - kLateral.size()));
    auto axial = column.find(layer + "_axial_mm");
    if (axial == column.end()) fail("column '" + header[i] + "' without '" + layer + "_axial_mm'");
    Motion m{layer, i, axial->second, std::nullopt};
    if (auto f = column.find(layer + "_force_n"); f != column.end()) m.force = f->second;
    motion.push_back(m);
  }

  // The rows: 0 is the start, n + 1 the state after step n.
  RunFile out;
  RunTrace& run = out.run;
  TipState start_true = TipState::Zero(), start_seen = TipState::Zero();
  bool have_start = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> row = cells(line);
    if (row.size() != header.size()) {
      fail("the row has " + std::to_string(row.size()) + " cells, the header " + std::to_string(header.size()));
    }
    const auto value = [&](std::size_t c) -> double {
      const std::optional<double> v = number(row[c]);
      if (!v) fail("column '" + header[c] + "': '" + row[c] + "' is not a number");
      return *v;
    };
    const std::optional<int> n = parseInteger(row[column["step"]]);
    if (!n || *n != (have_start ? static_cast<int>(run.steps.size()) + 1 : 0)) {
      fail("column 'step': '" + row[column["step"]] + "' where the row number " +
           std::to_string(have_start ? run.steps.size() + 1 : 0) + " belongs");
    }
    if (!have_start) {
      // The start configuration: the tip and the inputs before the first move.
      start_true = {value(column["x_tip_mm"]), value(column["y_tip_mm"]), value(column["k_tip"])};
      start_seen = has_estimates && !row[column["x_est_mm"]].empty()
                       ? TipState(value(column["x_est_mm"]), value(column["y_est_mm"]), value(column["k_est"]))
                       : start_true;
      run.initial_inputs = {value(column["x_base_mm"]), value(column["y_base_mm"]), value(column["y_template_mm"])};
      have_start = true;
      continue;
    }
    StepRecord s;
    s.step = static_cast<int>(run.steps.size());
    s.measured = true;  // a file without a sensor's columns: the sensor was the truth
    for (const Present& p : present) {
      const StepField& f = *p.field;
      const bool blank = row[p.columns.front()].empty();
      if (blank && f.columns == StepColumns::kMeasured) continue;  // the sensor did not see the tip
      std::visit(
          [&](auto m) {
            using T = std::remove_cvref_t<decltype(s.*m)>;
            T& v = s.*m;
            if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
              for (int k = 0; k < 3; ++k) v[k] = value(p.columns[static_cast<std::size_t>(k)]);
            } else if constexpr (std::is_same_v<T, Eigen::Matrix3d>) {
              for (int k = 0; k < 9; ++k) v(k / 3, k % 3) = value(p.columns[static_cast<std::size_t>(k)]);
            } else if constexpr (std::is_same_v<T, StopReason>) {
              const std::optional<StopReason> r = stopReasonFromName(row[p.columns[0]]);
              if (!r) fail("column 'stop': '" + row[p.columns[0]] + "' is not a stop reason");
              v = *r;
            } else if constexpr (std::is_same_v<T, std::string>) {
              v = row[p.columns[0]];
            } else if constexpr (std::is_same_v<T, bool>) {
              const double b = value(p.columns[0]);
              if (b != 0.0 && b != 1.0) fail("column '" + header[p.columns[0]] + "': '" + row[p.columns[0]] + "' is not 0 or 1");
              v = b != 0.0;
            } else if constexpr (std::is_same_v<T, int>) {
              const std::optional<int> i = parseInteger(row[p.columns[0]]);
              if (!i) fail("column '" + header[p.columns[0]] + "': '" + row[p.columns[0]] + "' is not an integer");
              v = *i;
            } else {
              v = value(p.columns[0]);
            }
          },
          f.member);
    }
    if (!has_estimates) {
      s.y_meas = s.y_after;
      s.y_est = s.y_after;
    }
    for (const Motion& m : motion) {
      if (row[m.lateral].empty()) continue;
      LayerShift shift{m.layer, value(m.lateral), value(m.axial), std::nullopt};
      if (m.force && !row[*m.force].empty()) shift.force_n = value(*m.force);
      s.motion.push_back(shift);
    }
    // Before the move: the state after the previous one (the start for the first).
    s.y_true = run.steps.empty() ? start_true : run.steps.back().y_after;
    s.y = run.steps.empty() ? start_seen : run.steps.back().y_est;
    run.steps.push_back(std::move(s));
  }
  if (!have_start) fail("no rows: the file has its header only");
  if (!run.steps.empty()) run.stop = run.steps.back().stop;

  // The sidecar names the run for people; without it the file's stem does.
  run.label = csv.stem().string();
  const std::filesystem::path meta_path = std::filesystem::path(csv).replace_extension(".meta.json");
  std::error_code ec;
  if (std::filesystem::is_regular_file(meta_path, ec)) {
    nlohmann::json meta;
    try {
      meta = nlohmann::json::parse(readFile(meta_path));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(meta_path.string() + ": " + e.what());
    }
    if (const std::string label = sidecarLabel(meta, &run); !label.empty()) run.label = label;
    out.has_metadata = true;
  }
  return out;
}

}  // namespace needlelab
