#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/session.h"

namespace needlelab {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "needlelab-session";
constexpr int kVersion = 1;

const char* jacobianName(JacobianSource j) {
  switch (j) {
    case JacobianSource::kBroyden: return "broyden";
    case JacobianSource::kModelCentralDifference: return "central-difference";
    case JacobianSource::kModelExact: return "exact";
  }
  return "broyden";
}

json vec3(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

}  // namespace

std::string sessionToJson(const Session& s) {
  json doc;
  doc["format"] = kFormat;
  doc["version"] = kVersion;
  doc["phantom"] = phantomJson(s.phantom);
  doc["selected_target"] = s.selected_target;
  doc["task"] = taskName(s.task);
  const ControllerSettings& c = s.controller;
  doc["controller"] = {{"name", c.name},
                       {"jacobian", jacobianName(c.jacobian)},
                       {"kp", vec3(c.kp)},
                       {"regulate", c.regulate},
                       {"regulation_bound_mm", c.regulation_bound_mm},
                       {"model_modulus_scale", c.model_modulus_scale},
                       {"max_insertion_step_mm", c.max_insertion_step_mm},
                       {"lateral_limit_mm", c.lateral_limit_mm},
                       {"goal_tolerance_mm", c.goal_tolerance_mm},
                       {"max_steps", c.max_steps}};
  json runs = json::array();
  for (const RunTrace& r : s.runs) {
    json steps = json::array();
    for (const StepRecord& st : r.steps) {
      steps.push_back({st.step, st.y[0], st.y[1], st.y[2], st.y_desired[0], st.y_desired[1],
                       st.y_desired[2], st.inputs[0], st.inputs[1], st.inputs[2], st.y_after[0],
                       st.y_after[1], st.y_after[2], st.err_mm, st.condition, st.min_stretch});
    }
    runs.push_back({{"label", r.label},
                    {"target", r.target_id},
                    {"task", taskName(r.task)},
                    {"controller", r.controller},
                    {"stop", stopReasonName(r.stop)},
                    {"initial_inputs", vec3(r.initial_inputs)},
                    {"step_columns",
                     "step,y0,y1,y2,yd0,yd1,yd2,x_base,y_base,y_template,ya0,ya1,ya2,err_mm,"
                     "condition,min_stretch"},
                    {"steps", steps}});
  }
  doc["runs"] = runs;
  return doc.dump(1) + "\n";
}

Session parseSession(const std::string& text, const std::string& source) {
  const JsonFields<SessionError> f(source);
  const json doc = f.parse(text);
  f.object(doc, "");
  if (f.string(doc, "", "format") != kFormat) f.fail("format", "not a NeedleLab session file");
  if (f.integer(doc, "", "version") != kVersion) {
    f.fail("version", "unsupported session version (this NeedleLab reads version 1)");
  }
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
  auto task = [&](const json& j, const std::string& path) {
    const std::string t = f.string(j, path, "task");
    if (t == "path") return Task::kPathFollowing;
    if (t == "point") return Task::kPointStabilization;
    f.fail(JsonFields<SessionError>::join(path, "task"), "expected \"path\" or \"point\"");
  };
  s.task = task(doc, "");
  const json& cj = f.object(f.member(doc, "", "controller"), "controller");
  const std::string name = f.string(cj, "controller", "name");
  try {
    s.controller = controllerByName(name);
  } catch (const std::invalid_argument& e) {
    f.fail("controller.name", e.what());
  }
  const std::string jac = f.string(cj, "controller", "jacobian");
  if (jac == "broyden") {
    s.controller.jacobian = JacobianSource::kBroyden;
  } else if (jac == "central-difference") {
    s.controller.jacobian = JacobianSource::kModelCentralDifference;
  } else if (jac == "exact") {
    s.controller.jacobian = JacobianSource::kModelExact;
  } else {
    f.fail("controller.jacobian", "expected broyden, central-difference or exact");
  }
  const json& kp = f.array(cj, "controller", "kp");
  if (kp.size() != 3) f.fail("controller.kp", "expected 3 gains");
  for (int i = 0; i < 3; ++i) s.controller.kp[i] = f.numberValue(kp[i], "controller.kp");
  s.controller.regulate = f.boolean(cj, "controller", "regulate", s.controller.regulate);
  s.controller.regulation_bound_mm = f.number(cj, "controller", "regulation_bound_mm");
  s.controller.model_modulus_scale = f.number(cj, "controller", "model_modulus_scale");
  s.controller.max_insertion_step_mm = f.number(cj, "controller", "max_insertion_step_mm");
  s.controller.lateral_limit_mm = f.number(cj, "controller", "lateral_limit_mm");
  s.controller.goal_tolerance_mm = f.number(cj, "controller", "goal_tolerance_mm");
  s.controller.max_steps = f.integer(cj, "controller", "max_steps");
  if (s.controller.model_modulus_scale <= 0.0) f.fail("controller.model_modulus_scale", "must be > 0");
  if (s.controller.max_steps < 1) f.fail("controller.max_steps", "must be >= 1");

  const json& runs = f.array(doc, "", "runs");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string at = JsonFields<SessionError>::index("runs", i);
    const json& rj = f.object(runs[i], at);
    RunTrace r;
    r.label = f.string(rj, at, "label");
    r.target_id = f.integer(rj, at, "target");
    r.task = task(rj, at);
    r.controller = f.string(rj, at, "controller");
    const std::string stop = f.string(rj, at, "stop");
    for (StopReason sr : {StopReason::kRunning, StopReason::kGoalReached, StopReason::kStepLimit,
                          StopReason::kSolverFailure, StopReason::kSafetyAbort}) {
      if (stop == stopReasonName(sr)) r.stop = sr;
    }
    const json& init = f.array(rj, at, "initial_inputs");
    if (init.size() != 3) f.fail(at + ".initial_inputs", "expected 3 numbers");
    for (int k = 0; k < 3; ++k) r.initial_inputs[k] = f.numberValue(init[k], at + ".initial_inputs");
    const json& steps = f.array(rj, at, "steps");
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const std::string sk = JsonFields<SessionError>::index(at + ".steps", k);
      if (!steps[k].is_array() || steps[k].size() != 16) f.fail(sk, "expected 16 numbers");
      double v[16];
      for (int c = 0; c < 16; ++c) v[c] = f.numberValue(steps[k][c], sk);
      StepRecord st;
      st.step = static_cast<int>(v[0]);
      st.y = TipState(v[1], v[2], v[3]);
      st.y_desired = TipState(v[4], v[5], v[6]);
      st.inputs = Inputs(v[7], v[8], v[9]);
      st.y_after = TipState(v[10], v[11], v[12]);
      st.err_mm = v[13];
      st.condition = v[14];
      st.min_stretch = v[15];
      r.steps.push_back(st);
    }
    s.runs.push_back(std::move(r));
  }
  return s;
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
  writeFileAtomically(file, sessionToJson(session));
}

}  // namespace needlelab
