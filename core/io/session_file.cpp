#include "io/session_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <type_traits>
#include <variant>

#include "control/registry.h"
#include "control/step_fields.h"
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
  static const StepRecord kDefault;
  json j = json::object();
  for (const StepField& f : stepRecordFields()) {
    std::visit(
        [&](auto m) {
          if (f.in_file == StepInFile::kWhenSet && st.*m == kDefault.*m) return;
          using T = std::remove_cvref_t<decltype(st.*m)>;
          if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
            j[f.key] = vec3(st.*m);
          } else if constexpr (std::is_same_v<T, Eigen::Matrix3d>) {
            j[f.key] = matrix3(st.*m);
          } else if constexpr (std::is_same_v<T, double>) {
            j[f.key] = extended(st.*m);
          } else if constexpr (std::is_same_v<T, StopReason>) {
            j[f.key] = stopReasonName(st.*m);
          } else {
            j[f.key] = st.*m;
          }
        },
        f.member);
  }
  // The structured fields (kStructuredStepFields), only when set: other sessions stay as they
  // were. A moving tissue's displacements:
  for (const LayerShift& m : st.motion) {
    json e = {{"layer", m.layer}, {"lateral_mm", m.lateral_mm}, {"axial_mm", m.axial_mm}};
    if (m.force_n) e["force_n"] = *m.force_n;  // a supported layer's
    j["motion"].push_back(std::move(e));
  }
  if (st.predicted.count > 0) {  // a predictive controller's planned tips
    json& p = j["predicted"] = json::array();
    for (int k = 0; k < st.predicted.count; ++k) p.push_back(vec3(st.predicted.tips[static_cast<std::size_t>(k)]));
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
  StopReason stop(const json& j, const std::string& path, const char* key = "stop") const {
    const std::string s = f_.string(j, path, key);
    const std::optional<StopReason> r = stopReasonFromName(s);
    if (!r) {
      f_.fail(Fields::join(path, key),
              "unknown stop reason \"" + s +
                  "\" (expected running, goal, step-limit, solver-failure, safety-abort, "
                  "at-depth, infeasible or controller-error)");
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
    const std::span<const StepField> fields = stepRecordFields();
    f_.onlyKeysWhere(j, path, [&](const std::string& key) {
      return std::any_of(fields.begin(), fields.end(), [&](const StepField& f) { return key == f.key; }) ||
             std::any_of(std::begin(kStructuredStepFields), std::end(kStructuredStepFields),
                         [&](const char* k) { return key == k; });
    });
    StepRecord st;
    for (const StepField& f : fields) {
      if (f.in_file != StepInFile::kRequired && !j.contains(f.key)) continue;  // the default
      std::visit(
          [&](auto m) {
            using T = std::remove_cvref_t<decltype(st.*m)>;
            if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
              st.*m = vec(j, path, f.key);
            } else if constexpr (std::is_same_v<T, Eigen::Matrix3d>) {
              st.*m = matrix(j, path, f.key);
            } else if constexpr (std::is_same_v<T, double>) {
              st.*m = extendedNumber(j, path, f.key);
            } else if constexpr (std::is_same_v<T, int>) {
              st.*m = f_.integer(j, path, f.key);
            } else if constexpr (std::is_same_v<T, bool>) {
              if (!j.contains(f.key)) f_.fail(Fields::join(path, f.key), "missing field");
              st.*m = f_.boolean(j, path, f.key, false);
            } else if constexpr (std::is_same_v<T, std::string>) {
              st.*m = f_.string(j, path, f.key);
            } else {
              static_assert(std::is_same_v<T, StopReason>);
              st.*m = stop(j, path, f.key);
            }
          },
          f.member);
    }
    // Steps written before the sensor model saw every tip; before the filter, the estimate
    // was the measurement.
    if (!j.contains("measured")) st.measured = true;
    if (!j.contains("y_est")) st.y_est = st.y_meas;
    // The bevel input (issue 28): the table reads its fields; their ranges are checked here.
    if (!(st.bevel_fraction >= 0.0 && st.bevel_fraction <= 1.0)) {
      f_.fail(Fields::join(path, "bevel_fraction"), "expected a fraction in [0, 1]");
    }
    if (st.bevel_orientation != 1 && st.bevel_orientation != -1) {
      f_.fail(Fields::join(path, "bevel_orientation"), "expected 1 or -1");
    }
    if (st.bevel_flips < 0) f_.fail(Fields::join(path, "bevel_flips"), "expected a count >= 0");
    if (j.contains("motion")) {  // a moving tissue's displacements
      const json& mj = f_.array(j, path, "motion");
      for (std::size_t k = 0; k < mj.size(); ++k) {
        const std::string at = Fields::index(Fields::join(path, "motion"), k);
        f_.object(mj[k], at);
        f_.onlyKeys(mj[k], at, {"layer", "lateral_mm", "axial_mm", "force_n"});
        LayerShift shift{f_.string(mj[k], at, "layer"), f_.number(mj[k], at, "lateral_mm"),
                         f_.number(mj[k], at, "axial_mm"), std::nullopt};
        if (mj[k].contains("force_n")) shift.force_n = f_.number(mj[k], at, "force_n");
        st.motion.push_back(std::move(shift));
      }
    }
    if (j.contains("predicted")) {  // a predictive controller's planned tips
      const json& p = f_.array(j, path, "predicted");
      const std::string at = Fields::join(path, "predicted");
      if (p.size() > static_cast<std::size_t>(kMaxHorizonSteps)) {
        f_.fail(at, "at most " + std::to_string(kMaxHorizonSteps) + " predicted tips");
      }
      st.predicted.count = static_cast<int>(p.size());
      for (std::size_t k = 0; k < p.size(); ++k) {
        const std::string ak = Fields::index(at, static_cast<int>(k));
        if (!p[k].is_array() || p[k].size() != 3) f_.fail(ak, "expected 3 numbers");
        for (int c = 0; c < 3; ++c) {
          st.predicted.tips[k][c] = f_.numberValue(p[k][c], Fields::index(ak, c));
        }
      }
    }
    return st;
  }

 private:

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
    if (r.scene) {  // made with another needle, template or tissue than the phantom's
      Phantom made_with;
      made_with.name = s.phantom.name;
      made_with.scene = *r.scene;
      rj["scene"] = phantomJson(made_with, relative_to);
    }
    runs.push_back(std::move(rj));
  }
  doc["runs"] = runs;
  if (!s.notes.empty()) doc["notes"] = s.notes;
  // The results' tables, when there are any (a session without stays as it was).
  const auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  if (!s.study.empty()) {
    json rows = json::array();
    for (const StudyResultRow& r : s.study) {
      rows.push_back({{"target", r.target_id},
                      {"depth_mm", r.depth_mm},
                      {"y_mm", r.y_mm},
                      {"task", taskName(r.task)},
                      {"controller", r.controller},
                      {"p_base", r.p_base},
                      {"p_template", r.p_template ? json(*r.p_template) : json(nullptr)},
                      {"stop", stopReasonName(r.stop)}});
    }
    doc["study"] = rows;
  }
  if (!s.campaign.empty()) {
    json rows = json::array();
    for (const CampaignResultRow& r : s.campaign) {
      rows.push_back({{"target", r.target_id},
                      {"task", taskName(r.task)},
                      {"controller", r.controller},
                      {"n", r.n},
                      {"success_rate", number(r.success_rate)},
                      {"hit_rate", number(r.hit_rate)},
                      {"pass_distance_p50_mm", number(r.pass_distance_p50_mm)},
                      {"pass_distance_p95_mm", number(r.pass_distance_p95_mm)},
                      {"p_base_p95", number(r.p_base_p95)},
                      {"p_template_p95", number(r.p_template_p95)},
                      {"min_stretch_p05", number(r.min_stretch_p05)}});
    }
    doc["campaign"] = rows;
  }
  return doc.dump(1) + "\n";
}

namespace {

/// A number of a results row, or NaN for null (no sample gave one).
double numberOrNan(const Fields& f, const json& j, const std::string& path, const char* key) {
  if (j.contains(key) && j.at(key).is_null()) return std::numeric_limits<double>::quiet_NaN();
  return f.number(j, path, key);
}

std::vector<StudyResultRow> readStudyRows(const Fields& f, const SessionReader& read, const json& doc) {
  std::vector<StudyResultRow> out;
  const json& rows = f.array(doc, "", "study");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string at = Fields::index("study", i);
    const json& rj = f.object(rows[i], at);
    f.onlyKeys(rj, at, {"target", "depth_mm", "y_mm", "task", "controller", "p_base", "p_template", "stop"});
    StudyResultRow r;
    r.target_id = f.integer(rj, at, "target");
    r.depth_mm = f.number(rj, at, "depth_mm");
    r.y_mm = f.number(rj, at, "y_mm");
    r.task = read.task(rj, at);
    r.controller = f.string(rj, at, "controller");
    r.p_base = f.number(rj, at, "p_base");
    if (!f.member(rj, at, "p_template").is_null()) r.p_template = f.number(rj, at, "p_template");
    r.stop = read.stop(rj, at);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<CampaignResultRow> readCampaignRows(const Fields& f, const SessionReader& read, const json& doc) {
  std::vector<CampaignResultRow> out;
  const json& rows = f.array(doc, "", "campaign");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string at = Fields::index("campaign", i);
    const json& rj = f.object(rows[i], at);
    f.onlyKeys(rj, at, {"target", "task", "controller", "n", "success_rate", "hit_rate",
                        "pass_distance_p50_mm", "pass_distance_p95_mm", "p_base_p95",
                        "p_template_p95", "min_stretch_p05"});
    CampaignResultRow r;
    r.target_id = f.integer(rj, at, "target");
    r.task = read.task(rj, at);
    r.controller = f.string(rj, at, "controller");
    r.n = f.integer(rj, at, "n");
    if (r.n < 0) f.fail(at + ".n", "must be >= 0");
    r.success_rate = numberOrNan(f, rj, at, "success_rate");
    r.hit_rate = numberOrNan(f, rj, at, "hit_rate");
    r.pass_distance_p50_mm = numberOrNan(f, rj, at, "pass_distance_p50_mm");
    r.pass_distance_p95_mm = numberOrNan(f, rj, at, "pass_distance_p95_mm");
    r.p_base_p95 = numberOrNan(f, rj, at, "p_base_p95");
    r.p_template_p95 = numberOrNan(f, rj, at, "p_template_p95");
    r.min_stretch_p05 = numberOrNan(f, rj, at, "min_stretch_p05");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

Session parseSession(const std::string& text, const std::string& source, std::vector<std::string>* problems) {
  const Fields f(source);
  const json doc = f.parse(text);
  f.object(doc, "");
  if (f.string(doc, "", "format") != kFormat) f.fail("format", "not a NeedleLab session file");
  const int version = f.formatVersion(doc, "version", kSessionFormatVersion, 1);
  f.onlyKeys(doc, "", {"format", "version", "phantom", "selected_target", "task", "controller",
                       "runs", "notes", "study", "campaign"});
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
                          "initial_inputs", "steps", "scene"});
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
    if (version >= 2 && rj.contains("scene")) {
      try {
        r.scene = phantomFromJson(rj["scene"], source, at + ".scene.").scene;
      } catch (const PhantomError& e) {
        throw SessionError(e.what());
      }
    }
    const json& steps = f.array(rj, at, "steps");
    r.steps.reserve(steps.size());
    for (std::size_t k = 0; k < steps.size(); ++k) {
      r.steps.push_back(read.step(steps[k], Fields::index(at + ".steps", k)));
    }
    s.runs.push_back(std::move(r));
  }
  // The results' tables: a damaged one is left out (and said) rather than lose the session.
  const auto table = [&](const char* key, auto readRows, auto& into) {
    if (!doc.contains(key)) return;
    try {
      into = readRows(f, read, doc);
    } catch (const SessionError& e) {
      if (!problems) throw;
      problems->push_back(std::string(e.what()) + " (the " + key + " table was left out)");
    }
  };
  table("study", readStudyRows, s.study);
  table("campaign", readCampaignRows, s.campaign);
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
  std::string text = readFileOr<SessionError>(file, kMaxNotesBytes);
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

Session loadSession(const std::filesystem::path& file, std::vector<std::string>* problems) {
  const std::string text = readFileOr<SessionError>(file);
  return parseSession(text, file.string(), problems);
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
