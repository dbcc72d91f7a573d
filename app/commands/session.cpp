// `needlelab session`: writes a session file the window opens, with a target, task and
// controller chosen, runs already made and kept for overlaying, and notes shown beside the
// slice. The bundled examples (resources/examples/) are made with it (.ci/examples).

#include <memory>
#include <ostream>
#include <sstream>

#include "command.h"
#include "io/atomic_file.h"
#include "control/registry.h"
#include "control/target_sensor.h"
#include "io/phantom_file.h"
#include "io/session_file.h"
#include "session/session.h"
#include "study/study.h"

namespace needlelab::cli {

namespace {

struct SessionOptions {
  std::string phantom, out, target, task = "point", controller = "data", notes, entry,
      target_sensor;
  std::vector<std::string> add_targets;  // DEPTH,Y[,ID]
  std::vector<std::string> runs;         // TASK:CONTROLLER[;KEY=VALUE...]
  std::vector<std::string> set;          // KEY=VALUE
};

Task taskOption(const std::string& option, const std::string& text) {
  const std::optional<Task> t = taskFromName(text);
  if (!t) throw UsageError(option + ": '" + text + "' is not a task (path or point)");
  return *t;
}

/// "DEPTH,Y" or "DEPTH,Y,ID": a target added to the phantom (the next free id if none).
Target targetOption(const std::string& text, const Phantom& phantom) {
  const std::vector<std::string> parts = listOption("--add-target", text);
  if (parts.size() != 2 && parts.size() != 3) {
    throw UsageError("--add-target: '" + text + "' is not DEPTH,Y or DEPTH,Y,ID (mm)");
  }
  Target t;
  t.depth_mm = decimalOption("--add-target", parts[0]);
  t.y_mm = decimalOption("--add-target", parts[1]);
  if (parts.size() == 3) {
    t.id = integerOption("--add-target", parts[2], 1);
  } else {
    for (const Target& o : phantom.targets) t.id = std::max(t.id, o.id);
    ++t.id;
  }
  return t;
}

/// The controller of the panel and of each run: its name's settings, then --set in order.
ControllerSettings controllerOption(const std::string& option, const std::string& name,
                                    const std::vector<std::pair<std::string, std::string>>& set) {
  StudySpec spec;
  spec.settings = set;
  try {
    return studyControllerSettings(spec, name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(option + ": " + e.what());
  }
}

int runSessionCommand(const SessionOptions& o, CommandContext& ctx) {
  const std::string file = o.phantom.empty() ? defaultPhantom() : o.phantom;
  checkOutputFileOption("--out", o.out, {".nlsession"}, {{"--phantom", file}, {"--notes", o.notes}});
  Session s;
  s.phantom = loadPhantom(file);
  applyEntryOption(o.entry, s.phantom);
  for (const std::string& text : o.add_targets) s.phantom.targets.push_back(targetOption(text, s.phantom));
  if (const std::string why = validateTargets(s.phantom.scene, s.phantom.targets); !why.empty()) {
    throw UsageError("--add-target: " + why);
  }
  if (s.phantom.targets.empty()) throw UsageError(file + ": the phantom has no targets");
  s.selected_target = o.target.empty() ? s.phantom.targets.front().id
                                       : integerOption("--target", o.target, 0);
  if (s.phantom.findTarget(s.selected_target) == nullptr) {
    throw UsageError("--target: the phantom has no target " + std::to_string(s.selected_target));
  }
  s.task = taskOption("--task", o.task);
  std::vector<std::pair<std::string, std::string>> set;
  if (!o.target_sensor.empty()) {
    if (const std::string why = validateTargetSensorSpec(o.target_sensor); !why.empty()) {
      throw UsageError("--target-sensor: " + why);
    }
    set.emplace_back("target_sensor", o.target_sensor);
  }
  for (const std::string& kv : o.set) set.push_back(settingOption("--set", kv));
  s.controller = controllerOption("--controller", o.controller, set);
  if (!o.notes.empty()) {
    try {
      s.notes = loadNotes(o.notes);
    } catch (const SessionError& e) {
      throw UsageError(std::string("--notes: ") + e.what());
    }
  }
  // The kept runs, made as the study makes them (one target, one task, one controller each).
  for (const std::string& run : o.runs) {
    // TASK:CONTROLLER, then this run's own settings after semicolons.
    std::vector<std::string> parts;
    std::istringstream in(run);
    for (std::string part; std::getline(in, part, ';');) parts.push_back(part);
    const std::size_t colon = parts.empty() ? std::string::npos : parts[0].find(':');
    if (colon == std::string::npos) {
      throw UsageError("--run: '" + run + "' is not TASK:CONTROLLER[;KEY=VALUE...]");
    }
    StudySpec spec;
    spec.target_ids = {s.selected_target};
    spec.tasks = {taskOption("--run", parts[0].substr(0, colon))};
    spec.controllers = {parts[0].substr(colon + 1)};
    spec.settings = set;
    for (std::size_t i = 1; i < parts.size(); ++i) spec.settings.push_back(settingOption("--run", parts[i]));
    spec.jobs = 1;
    try {
      validateStudySpec(s.phantom, spec);
    } catch (const std::invalid_argument& e) {
      throw UsageError("--run " + run + ": " + e.what());
    }
    const RunResult r = runStudy(s.phantom, spec).front();
    RunTrace t = traceOf(r, runDisplayName(r.plan.target.id, r.task, r.settings));
    ctx.out << t.label << ": " << stopReasonName(r.stop) << " after " << r.steps
            << " steps, minimum stretch " << r.min_stretch << '\n';
    s.runs.push_back(std::move(t));
  }
  saveSession(s, o.out);
  ctx.out << "session written to " << o.out << '\n';
  return kExitOk;
}

}  // namespace

void defineSession(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "session", "Write a session file for the window: a target, task and controller chosen, "
                 "runs made and kept for overlaying, notes shown beside the slice.");
  auto o = std::make_shared<SessionOptions>();
  addPhantomOption(*sub, o->phantom);
  addEntryOption(*sub, o->entry);
  sub->add_option("--out", o->out, "the session file to write")->type_name("FILE.nlsession")->required();
  sub->add_option("--add-target", o->add_targets,
                  "add a target at DEPTH,Y mm (and ID; the next free id if none); repeatable")
      ->type_name("DEPTH,Y[,ID]");
  sub->add_option("--target", o->target, "the selected target's id")
      ->type_name("ID")
      ->default_str("the phantom's first target");
  sub->add_option("--task", o->task, "the panel's task: path or point")->type_name("TASK")->default_str("point");
  sub->add_option("--controller", o->controller, "the panel's controller (" + acceptedControllerNames() + ")")
      ->type_name("NAME")
      ->default_str("data");
  sub->add_option("--target-sensor", o->target_sensor,
                  "how the controller sees the target, for the panel and every run: ideal "
                  "(where it is) or ultrasound:S (observed with S mm of noise each step; it aims "
                  "at the running estimate)")
      ->type_name("SPEC")
      ->default_str("ideal");
  sub->add_option("--set", o->set, "a controller setting KEY=VALUE, for the panel and every run; repeatable")
      ->type_name("KEY=VALUE");
  sub->add_option("--run", o->runs,
                  "run a controller on the selected target and keep the run (e.g. path:data, "
                  "point:mech-50, 'point:mech;min_stretch=0.95' with settings of its own after "
                  "semicolons); repeatable, in order")
      ->type_name("TASK:CONTROLLER[;KEY=VALUE...]");
  sub->add_option("--notes", o->notes,
                  "a text file shown beside the slice: the first line is the title, paragraphs "
                  "separated by blank lines")
      ->type_name("FILE");
  sub->callback([o, &ctx] { ctx.status = runSessionCommand(*o, ctx); });
}

}  // namespace needlelab::cli
