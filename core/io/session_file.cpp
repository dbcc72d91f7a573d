#include "io/session_file.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "control/registry.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/phantom_file.h"
#include "io/settings_json.h"

namespace needlelab {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "needlelab-session";
using Fields = JsonFields<SessionError>;

json vec3(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

json matrix3(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

/// A number that may be infinite (cond(J) of a singular J): JSON has no infinity, so it is
/// written as the string "inf".
json extended(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

json stepJson(const StepRecord& st) {
  json j = {{"step", st.step},
            {"y", vec3(st.y)},
            {"y_true", vec3(st.y_true)},
            {"y_desired", vec3(st.y_desired)},
            {"error", vec3(st.error)},
            {"jacobian", matrix3(st.jacobian)},
            {"condition", extended(st.condition)},
            {"dx_raw", vec3(st.dx_raw)},
            {"dx_applied", vec3(st.dx_applied)},
            {"damped", st.damped},
            {"regulated", st.regulated},
            {"insertion_clipped", st.insertion_clipped},
            {"lateral_limited", st.lateral_limited},
            {"ls_residual", st.ls_residual},
            {"predicted_stretch", st.predicted_stretch},
            {"base_budget_active", st.base_budget_active},
            {"template_budget_active", st.template_budget_active},
            {"stretch_active", st.stretch_active},
            {"inputs", vec3(st.inputs)},
            {"y_after", vec3(st.y_after)},
            {"measured", st.measured},
            {"y_meas", vec3(st.y_meas)},
            {"y_est", vec3(st.y_est)},
            {"filter_gain", matrix3(st.filter_gain)},
            {"filter_covariance", matrix3(st.filter_covariance)},
            {"err_mm", st.err_mm},
            {"min_stretch", st.min_stretch},
            {"newton_iterations", st.newton_iterations},
            {"stop", stopReasonName(st.stop)}};
  if (!st.message.empty()) j["message"] = st.message;
  // The bevel input (issue 28), only where the bevel was used: older files stay as they were.
  if (st.bevel_fraction != 0.0 || st.bevel_flips != 0 || st.bevel_orientation != 1 ||
      !st.bevel_column.isZero()) {
    j["bevel"] = {{"fraction", st.bevel_fraction},
                  {"column", vec3(st.bevel_column)},
                  {"orientation", st.bevel_orientation},
                  {"flips", st.bevel_flips}};
  }
  return j;
}

/// Reads the fields of one document version.
class SessionReader {
 public:
  SessionReader(const Fields& f, int version) : f_(f), version_(version) {}

  Eigen::Vector3d vec(const json& j, const std::string& path, const char* key) const {
    const json& v = f_.array(j, path, key);
    const std::string at = Fields::join(path, key);
    if (v.size() != 3) f_.fail(at, "expected 3 numbers");
    return {f_.numberValue(v[0], at + "[0]"), f_.numberValue(v[1], at + "[1]"),
            f_.numberValue(v[2], at + "[2]")};
  }
  Eigen::Matrix3d matrix(const json& j, const std::string& path, const char* key) const {
    const json& rows = f_.array(j, path, key);
    const std::string at = Fields::join(path, key);
    if (rows.size() != 3) f_.fail(at, "expected 3 rows of 3 numbers");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const std::string ar = Fields::index(at, r);
      if (!rows[r].is_array() || rows[r].size() != 3) f_.fail(ar, "expected 3 numbers");
      for (int c = 0; c < 3; ++c) m(r, c) = f_.numberValue(rows[r][c], Fields::index(ar, c));
    }
    return m;
  }
  double extendedNumber(const json& j, const std::string& path, const char* key) const {
    const json& v = f_.member(j, path, key);
    if (v.is_string() && (v == "inf" || v == "-inf")) {
      return v == "inf" ? std::numeric_limits<double>::infinity()
                        : -std::numeric_limits<double>::infinity();
    }
    return f_.numberValue(v, Fields::join(path, key));
  }
  Task task(const json& j, const std::string& path) const {
    const std::string t = f_.string(j, path, "task");
    const std::optional<Task> task = taskFromName(t);
    if (!task) f_.fail(Fields::join(path, "task"), "expected \"path\" or \"point\", got \"" + t + "\"");
    return *task;
  }
  StopReason stop(const json& j, const std::string& path) const {
    const std::string s = f_.string(j, path, "stop");
    const std::optional<StopReason> r = stopReasonFromName(s);
    if (!r) {
      f_.fail(Fields::join(path, "stop"),
              "unknown stop reason \"" + s +
                  "\" (expected running, goal, step-limit, solver-failure, safety-abort, "
                  "at-depth or infeasible)");
    }
    return *r;
  }

  ControllerSettings controller(const json& j, const std::string& path) const {
    if (version_ >= 2) return controllerSettingsFromJson(j, f_, path);
    return controllerV1(j, path);
  }

  StepRecord step(const json& j, const std::string& path) const {
    if (version_ == 1) return stepV1(j, path);
    f_.object(j, path);
    f_.onlyKeys(j, path,
                {"step", "y", "y_true", "y_desired", "error", "jacobian", "condition", "dx_raw",
                 "dx_applied", "damped", "regulated", "insertion_clipped", "lateral_limited",
                 "ls_residual", "predicted_stretch", "base_budget_active",
                 "template_budget_active", "stretch_active", "inputs", "y_after", "measured", "y_meas", "y_est", "filter_gain",
                 "filter_covariance", "err_mm", "min_stretch", "newton_iterations", "stop",
                 "message", "bevel"});
    StepRecord st;
    st.step = f_.integer(j, path, "step");
    st.y = vec(j, path, "y");
    st.y_true = vec(j, path, "y_true");
    st.y_desired = vec(j, path, "y_desired");
    st.error = vec(j, path, "error");
    st.jacobian = matrix(j, path, "jacobian");
    st.condition = extendedNumber(j, path, "condition");
    st.dx_raw = vec(j, path, "dx_raw");
    st.dx_applied = vec(j, path, "dx_applied");
    st.damped = f_.boolean(j, path, "damped", false);
    st.regulated = f_.boolean(j, path, "regulated", false);
    st.insertion_clipped = f_.boolean(j, path, "insertion_clipped", false);
    st.lateral_limited = f_.boolean(j, path, "lateral_limited", false);
    // Written since the constrained law came (absent: an unconstrained step).
    st.ls_residual = f_.number(j, path, "ls_residual", 0.0);
    st.predicted_stretch = f_.number(j, path, "predicted_stretch", 0.0);
    st.base_budget_active = f_.boolean(j, path, "base_budget_active", false);
    st.template_budget_active = f_.boolean(j, path, "template_budget_active", false);
    st.stretch_active = f_.boolean(j, path, "stretch_active", false);
    st.inputs = vec(j, path, "inputs");
    st.y_after = vec(j, path, "y_after");
    st.measured = f_.boolean(j, path, "measured", true);
    st.y_meas = vec(j, path, "y_meas");
    // Written since the filter came (same format version: absent means the measurement).
    st.y_est = j.contains("y_est") ? vec(j, path, "y_est") : st.y_meas;
    if (j.contains("filter_gain")) st.filter_gain = matrix(j, path, "filter_gain");
    if (j.contains("filter_covariance")) st.filter_covariance = matrix(j, path, "filter_covariance");
    st.err_mm = f_.number(j, path, "err_mm");
    st.min_stretch = f_.number(j, path, "min_stretch");
    st.newton_iterations = f_.integer(j, path, "newton_iterations", 0);
    st.stop = stop(j, path);
    st.message = f_.string(j, path, "message", "");
    if (j.contains("bevel")) bevel(j["bevel"], Fields::join(path, "bevel"), st);
    return st;
  }

 private:
  /// The step's bevel input (issue 28): fraction in [0, 1], column, orientation ±1, flips ≥ 0.
  void bevel(const json& b, const std::string& path, StepRecord& st) const {
    f_.object(b, path);
    f_.onlyKeys(b, path, {"fraction", "column", "orientation", "flips"});
    st.bevel_fraction = f_.number(b, path, "fraction");
    if (!(st.bevel_fraction >= 0.0 && st.bevel_fraction <= 1.0)) {
      f_.fail(Fields::join(path, "fraction"), "expected a fraction in [0, 1]");
    }
    st.bevel_column = vec(b, path, "column");
    st.bevel_orientation = f_.integer(b, path, "orientation");
    if (st.bevel_orientation != 1 && st.bevel_orientation != -1) {
      f_.fail(Fields::join(path, "orientation"), "expected 1 or -1");
    }
    st.bevel_flips = f_.integer(b, path, "flips");
    if (st.bevel_flips < 0) f_.fail(Fields::join(path, "flips"), "expected a count >= 0");
  }

  // Version 1: name, jacobian and 8 numbers; the rest were not saved (defaults).
  ControllerSettings controllerV1(const json& cj, const std::string& path) const {
    f_.object(cj, path);
    const std::string jac = f_.string(cj, path, "jacobian");
    const bool regulate = f_.boolean(cj, path, "regulate", true);
    std::string kind;
    if (jac == "broyden") {
      kind = regulate ? "data" : "data-raw";
    } else if (jac == "central-difference") {
      kind = "mech";
    } else if (jac == "exact") {
      kind = "mech-exact";
    } else {
      f_.fail(Fields::join(path, "jacobian"), "expected broyden, central-difference or exact");
    }
    const ControllerKind* k = findControllerKind(kind);
    ControllerSettings s;
    s.kind = kind;
    s = *k->parse(k->name_of(s));
    s.name = f_.string(cj, path, "name");
    const Eigen::Vector3d kp = vec(cj, path, "kp");
    s.kp = kp;
    s.regulation_bound_mm = f_.number(cj, path, "regulation_bound_mm");
    s.model_modulus_scale = f_.number(cj, path, "model_modulus_scale");
    s.max_insertion_step_mm = f_.number(cj, path, "max_insertion_step_mm");
    s.lateral_limit_mm = f_.number(cj, path, "lateral_limit_mm");
    s.goal_tolerance_mm = f_.number(cj, path, "goal_tolerance_mm");
    s.max_steps = f_.integer(cj, path, "max_steps");
    if (const std::optional<SettingsProblem> p = checkControllerSettings(s)) {
      f_.fail(Fields::join(path, p->key), p->what);
    }
    return s;
  }

  // Version 1: step,y0,y1,y2,yd0,yd1,yd2,x_base,y_base,y_template,ya0,ya1,ya2,err_mm,
  // condition,min_stretch.
  StepRecord stepV1(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 16) f_.fail(path, "expected 16 numbers");
    double v[16];
    for (int c = 0; c < 16; ++c) v[c] = f_.numberValue(j[c], Fields::index(path, c));
    StepRecord st;
    if (v[0] != std::floor(v[0]) || v[0] < 0.0 || v[0] > 1e6) {
      f_.fail(Fields::index(path, 0), "the step number must be an integer from 0 to 1000000");
    }
    st.step = static_cast<int>(v[0]);
    st.y = st.y_true = TipState(v[1], v[2], v[3]);
    st.y_desired = TipState(v[4], v[5], v[6]);
    st.error = st.y - st.y_desired;
    st.inputs = Inputs(v[7], v[8], v[9]);
    st.y_after = st.y_meas = st.y_est = TipState(v[10], v[11], v[12]);
    st.measured = true;
    st.err_mm = v[13];
    st.condition = v[14];
    st.min_stretch = v[15];
    return st;
  }

  const Fields& f_;
  int version_;
};

}  // namespace

std::string sessionToJson(const Session& s, const std::filesystem::path& relative_to) {
  json doc;
  doc["format"] = kFormat;
  doc["version"] = kSessionFormatVersion;
  doc["phantom"] = phantomJson(s.phantom, relative_to);
  doc["selected_target"] = s.selected_target;
  doc["task"] = taskName(s.task);
  doc["controller"] = controllerSettingsJson(s.controller);
  json runs = json::array();
  for (const RunTrace& r : s.runs) {
    json steps = json::array();
    for (const StepRecord& st : r.steps) steps.push_back(stepJson(st));
    json rj = {{"label", r.label},
               {"target", r.target_id},
               {"task", taskName(r.task)},
               {"controller", controllerSettingsJson(r.controller)},
               {"stop", stopReasonName(r.stop)},
               {"initial_inputs", vec3(r.initial_inputs)},
               {"steps", steps}};
    if (!r.message.empty()) rj["message"] = r.message;
    runs.push_back(std::move(rj));
  }
  doc["runs"] = runs;
  if (!s.notes.empty()) doc["notes"] = s.notes;
  return doc.dump(1) + "\n";
}

Session parseSession(const std::string& text, const std::string& source) {
  const Fields f(source);
  const json doc = f.parse(text);
  f.object(doc, "");
  if (f.string(doc, "", "format") != kFormat) f.fail("format", "not a NeedleLab session file");
  const int version = f.formatVersion(doc, "version", kSessionFormatVersion, 1);
  f.onlyKeys(doc, "", {"format", "version", "phantom", "selected_target", "task", "controller",
                       "runs", "notes"});
  const SessionReader read(f, version);
  Session s;
  try {
    s.phantom = phantomFromJson(f.member(doc, "", "phantom"), source, "phantom.");
  } catch (const PhantomError& e) {
    throw SessionError(e.what());
  }
  s.selected_target = f.integer(doc, "", "selected_target");
  if (s.selected_target != -1 && !s.phantom.findTarget(s.selected_target)) {
    f.fail("selected_target", "no target with id " + std::to_string(s.selected_target));
  }
  s.task = read.task(doc, "");
  s.controller = read.controller(f.member(doc, "", "controller"), "controller");
  s.notes = f.string(doc, "", "notes", "");

  const json& runs = f.array(doc, "", "runs");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string at = Fields::index("runs", i);
    const json& rj = f.object(runs[i], at);
    if (version >= 2) {
      f.onlyKeys(rj, at, {"label", "target", "task", "controller", "stop", "message",
                          "initial_inputs", "steps"});
    }
    RunTrace r;
    r.label = f.string(rj, at, "label");
    r.target_id = f.integer(rj, at, "target");
    r.task = read.task(rj, at);
    if (version >= 2) {
      r.controller = read.controller(f.member(rj, at, "controller"), at + ".controller");
    } else {
      // Version 1 kept the controller's name only.
      const std::string name = f.string(rj, at, "controller");
      try {
        r.controller = controllerByName(name);
      } catch (const std::invalid_argument& e) {
        f.fail(at + ".controller", e.what());
      }
    }
    r.stop = read.stop(rj, at);
    r.message = f.string(rj, at, "message", "");
    r.initial_inputs = read.vec(rj, at, "initial_inputs");
    const json& steps = f.array(rj, at, "steps");
    r.steps.reserve(steps.size());
    for (std::size_t k = 0; k < steps.size(); ++k) {
      r.steps.push_back(read.step(steps[k], Fields::index(at + ".steps", k)));
    }
    s.runs.push_back(std::move(r));
  }
  return s;
}

namespace {

/// The offset of the first byte that is not part of well-formed UTF-8 (RFC 3629: no
/// overlong forms, no surrogates, nothing beyond U+10FFFF), or npos.
std::size_t invalidUtf8At(const std::string& text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = p[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      len = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned b = p[i + k];
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}

}  // namespace

std::string loadNotes(const std::filesystem::path& file) {
  std::string text;
  try {
    text = readFile(file, kMaxNotesBytes);
  } catch (const std::runtime_error& e) {
    throw SessionError(e.what());
  }
  if (const std::size_t bad = invalidUtf8At(text); bad != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
    throw SessionError(file.string() + ": " + Fields::where(text, bad) +
                       ": not UTF-8 text (the byte " + byte + "); save the notes as UTF-8");
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  return text;
}

Session loadSession(const std::filesystem::path& file) {
  std::string text;
  try {
    text = readFile(file);
  } catch (const std::runtime_error& e) {
    throw SessionError(e.what());
  }
  return parseSession(text, file.string());
}

void saveSession(const Session& session, const std::filesystem::path& file) {
  std::string text;
  try {
    text = sessionToJson(session, file.parent_path().empty() ? "." : file.parent_path());
  } catch (const json::type_error& e) {
    // dump() refuses a string that is not UTF-8 (error 316), naming no file.
    throw SessionError(file.string() + ": not written: a text of the session is not UTF-8 (" +
                       e.what() + ")");
  }
  if (text.size() > kMaxDocumentBytes) {
    throw SessionError(file.string() + ": not written: the session would be " +
                       std::to_string(text.size()) + " bytes, more than the " +
                       std::to_string(kMaxDocumentBytes >> 20) + " MiB NeedleLab opens");
  }
  writeFileAtomically(file, text);
}

}  // namespace needlelab
