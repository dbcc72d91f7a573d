// `needlelab serve`: one controlled insertion over OpenIGTLink on 127.0.0.1 (core/igtl/,
// docs/OPENIGTLINK.md): streamed to a viewer such as 3D Slicer, or closed through a needle
// outside (a robot and a tracker: hardware in the loop).

#include <cmath>
#include <memory>
#include <ostream>

#include "command.h"
#include "control/registry.h"
#include "control/sensor.h"
#include "control/plan.h"
#include "igtl/serve.h"
#include "io/numbers.h"
#include "io/phantom_file.h"
#include "io/study_files.h"
#include "io/session_file.h"
#include "session/session.h"
#include "study/study.h"

namespace needlelab::cli {

namespace {

struct ServeOptions {
  std::string phantom, session, target, task, controller, mode = "stream", entry, steps;
  std::string measurement = igtlink::kTipMeasured;
  std::vector<std::string> set;
  std::string port = std::to_string(igtlink::kDefaultPort), timeout_s = "10", wait_s = "0",
              interval_s = "0";
};

std::chrono::milliseconds secondsOption(const std::string& option, const std::string& text) {
  const double s = decimalOption(option, text);
  if (s < 0.0 || s > 86400.0) throw UsageError(option + ": must be 0 to 86400 s");
  return std::chrono::milliseconds(static_cast<long long>(std::llround(s * 1000.0)));
}

int runServe(const ServeOptions& o, CommandContext& ctx) {
  if (!o.phantom.empty() && !o.session.empty()) throw UsageError("--phantom and --session: give one of them");
  if (o.mode != "stream" && o.mode != "loop") {
    throw UsageError("--mode: '" + o.mode + "' is not a mode (stream or loop)");
  }
  const int port = integerOption("--port", o.port, 0);
  if (port > 65535) throw UsageError("--port: must be at most 65535");
  const std::chrono::milliseconds timeout = secondsOption("--timeout-s", o.timeout_s);
  if (timeout.count() == 0) throw UsageError("--timeout-s: must be more than 0 s");
  const std::chrono::milliseconds wait = secondsOption("--wait-s", o.wait_s);
  const std::chrono::milliseconds interval = secondsOption("--interval-s", o.interval_s);
  const std::string input = !o.session.empty() ? o.session : o.phantom.empty() ? defaultPhantom() : o.phantom;
  if (!o.steps.empty()) {
    checkOutputFileOption("--steps", o.steps, {".csv"}, {{!o.session.empty() ? "--session" : "--phantom", input}});
  }
  if (o.measurement.empty() || o.measurement.size() > 20) {
    throw UsageError("--measurement: a device name of 1 to 20 characters");
  }

  // What to run: the session's choices, or the phantom's first target, and the options.
  Session s;
  if (!o.session.empty()) {
    try {
      s = loadSession(o.session);
    } catch (const SessionError& e) {
      throw UsageError(std::string("--session: ") + e.what());
    }
  } else {
    s.phantom = loadPhantom(o.phantom.empty() ? defaultPhantom() : o.phantom);
    s.controller = ControllerSettings{};
  }
  applyEntryOption(o.entry, s.phantom);
  if (s.phantom.targets.empty()) throw UsageError("the phantom has no targets");
  int target_id = s.selected_target;
  if (!o.target.empty()) target_id = integerOption("--target", o.target, 0);
  if (target_id < 0) target_id = s.phantom.targets.front().id;
  const Target* target = s.phantom.findTarget(target_id);
  if (!target) throw UsageError("--target: the phantom has no target " + std::to_string(target_id));
  Task task = s.task;
  if (!o.task.empty()) {
    const std::optional<Task> t = taskFromName(o.task);
    if (!t) throw UsageError("--task: '" + o.task + "' is not a task (path or point)");
    task = *t;
  } else if (o.session.empty()) {
    task = Task::kPointStabilization;
  }
  ControllerSettings settings = s.controller;
  if (!o.controller.empty() || o.session.empty() || !o.set.empty()) {
    StudySpec spec;
    for (const std::string& kv : o.set) spec.settings.push_back(settingOption("--set", kv));
    try {
      settings = studyControllerSettings(spec, o.controller.empty() ? "data" : o.controller);
    } catch (const std::invalid_argument& e) {
      throw UsageError("--controller: " + std::string(e.what()));
    }
  }

  const NeedleModel model(s.phantom.scene);
  TargetPlan plan;
  try {
    plan = planTarget(model, *target, 1.0, s.phantom.planning.entry);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--target " + std::to_string(target_id) + ": " + e.what());
  }
  ControlRun run(model, plan, task, settings);

  std::vector<igtlink::NamedPoint> targets;
  for (const Target& t : s.phantom.targets) {
    targets.push_back({t.name.empty() ? "Target " + std::to_string(t.id) : t.name, "Targets",
                       {t.depth_mm, t.y_mm, 0.0}, 1.0});
  }

  std::unique_ptr<igtlink::Server> server;
  try {
    server = std::make_unique<igtlink::Server>(port);
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--port: cannot listen on ") + e.what());
  }
  ctx.out << "listening on 127.0.0.1:" << server->port() << " (" << o.mode << ", target "
          << target_id << ", " << taskName(task) << ")" << std::endl;
  std::optional<igtlink::Connection> client =
      server->accept(wait.count() > 0 ? wait : std::chrono::milliseconds(1LL << 40));
  if (!client) {
    ctx.err << "serve: no client within " << o.wait_s << " s\n";
    return kExitNotConverged;
  }
  ctx.out << "client " << client->peer() << " connected" << std::endl;

  igtlink::ServeOptions so;
  so.timeout = timeout;
  so.interval = interval;
  so.measurement_device = o.measurement;
  igtlink::ServeOutcome outcome;
  if (o.mode == "stream") {
    outcome = igtlink::streamRun(run, *client, targets, so, server.get());
  } else {
    // The measurements' covariance as the run's sensor setting says (zero for "ideal").
    TipMeasurement probe;
    Rng scratch(0);
    makeSensor(settings.sensor)->measure(run.plant(), scratch, probe);
    outcome = igtlink::loopRun(run, *client, probe.covariance, so, server.get());
  }
  const double err = run.history().empty() ? 0.0 : run.history().back().err_mm;
  ctx.out << stopReasonName(run.stopReason()) << " after " << run.history().size()
          << " steps, error " << shortestDecimal(err) << " mm";
  if (!run.message().empty()) ctx.out << " (" << run.message() << ")";
  ctx.out << '\n';
  if (outcome.refused > 0) ctx.out << "refused " << outcome.refused << " other client(s)\n";
  if (!o.steps.empty()) {
    // The run as served, a stop by the link included (its reason in the last step's message).
    writeFileAtomically(o.steps, runStepsCsv(runResultOf(run, !o.controller.empty() ? o.controller : !o.session.empty() ? "session" : "data")));
    ctx.out << "steps written to " << o.steps << '\n';
  }
  if (!outcome.link_ok) {
    ctx.err << "serve: " << outcome.reason << '\n';
    return kExitNotConverged;
  }
  return kExitOk;
}

}  // namespace

void defineServe(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "serve", "Serve one controlled insertion over OpenIGTLink (protocol version 2) on 127.0.0.1: "
               "stream it to a viewer such as 3D Slicer, or close the loop through a needle robot "
               "and a tracker (docs/OPENIGTLINK.md).");
  auto o = std::make_shared<ServeOptions>();
  addPhantomOption(*sub, o->phantom);
  sub->add_option("--session", o->session,
                  "a session file (.nlsession): its phantom, selected target, task and controller")
      ->type_name("FILE");
  addEntryOption(*sub, o->entry);
  sub->add_option("--port", o->port, "the TCP port on 127.0.0.1 (0: any free port, printed)")
      ->type_name("N")
      ->default_str("18944");
  sub->add_option("--target", o->target, "the target's id")
      ->type_name("ID")
      ->default_str("the session's, or the phantom's first target");
  sub->add_option("--task", o->task, "path or point")->type_name("TASK")->default_str("the session's, or point");
  sub->add_option("--controller", o->controller, "the controller (" + acceptedControllerNames() + ")")
      ->type_name("NAME")
      ->default_str("the session's, or data");
  sub->add_option("--set", o->set, "a controller setting KEY=VALUE; repeatable")->type_name("KEY=VALUE");
  sub->add_option("--mode", o->mode,
                  "stream: send every step's NeedleTip, NeedleBase, Template, NeedleShape and "
                  "Status (and the Targets once) to the client; loop: answer each TRANSFORM "
                  "TipMeasured with BaseCommand, TemplateCommand and Command")
      ->type_name("stream|loop")
      ->default_str("stream");
  sub->add_option("--steps", o->steps,
                  "write the run's steps as served (the study's step CSV; a stop by the link is "
                  "the last step's stop and message)")
      ->type_name("FILE.csv");
  sub->add_option("--measurement", o->measurement, "loop: the device name of the measured tip")
      ->type_name("NAME")
      ->default_str("TipMeasured");
  sub->add_option("--timeout-s", o->timeout_s,
                  "loop: the longest wait for a measurement; stream: for the client to take a step "
                  "(then the run stops, the last command is held and a STATUS says why)")
      ->type_name("S")
      ->default_str("10");
  sub->add_option("--wait-s", o->wait_s, "the longest wait for a client (0: no limit)")
      ->type_name("S")
      ->default_str("0");
  sub->add_option("--interval-s", o->interval_s, "stream: a pause between steps, to watch them")
      ->type_name("S")
      ->default_str("0");
  sub->callback([o, &ctx] { ctx.status = runServe(*o, ctx); });
}

}  // namespace needlelab::cli
