#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <ostream>

#include "command.h"
#include "control/registry.h"
#include "io/phantom_file.h"
#include "io/study_files.h"
#include "study/study.h"

namespace needlelab::cli {

namespace {

struct StudyOptions {
  std::string phantom, out, targets, tasks, controllers, jobs;
  bool quiet = false, plots = false;
  bool targets_given = false, tasks_given = false, controllers_given = false;
};

int runStudyCommand(const StudyOptions& o, CommandContext& ctx) {
  std::ostream& out = ctx.out;
  std::ostream& err = ctx.err;
  if (o.plots && !ctx.hooks.study_plots) throw UsageError("--plots: this build has no chart renderer");
  if (o.out.empty()) throw UsageError("--out: give a directory");
  const std::string file = o.phantom.empty() ? defaultPhantom() : o.phantom;
  StudySpec spec;
  if (o.targets_given) {
    for (const std::string& id : listOption("--targets", o.targets)) {
      spec.target_ids.push_back(integerOption("--targets", id, 0));
    }
  }
  if (o.tasks_given) {
    spec.tasks.clear();
    for (const std::string& name : listOption("--tasks", o.tasks)) {
      const std::optional<Task> t = taskFromName(name);
      if (!t) throw UsageError("--tasks: unknown task '" + name + "' (accepted: path, point)");
      spec.tasks.push_back(*t);
    }
  }
  if (o.controllers_given) spec.controllers = listOption("--controllers", o.controllers);
  if (!o.jobs.empty()) spec.jobs = integerOption("--jobs", o.jobs, 1);
  const Phantom phantom = loadPhantom(file);
  try {
    validateStudySpec(phantom, spec);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // The output directory before any work, so that a typo does not cost a whole study.
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec || !std::filesystem::is_directory(o.out) || access(o.out.c_str(), W_OK) != 0) {
    throw UsageError("--out: " + o.out + ": not a writable directory" +
                     (ec ? " (" + ec.message() + ")" : std::string()));
  }

  // Progress: a live line on a terminal, otherwise a line every 10 %.
  const bool tty = isatty(STDERR_FILENO) == 1;
  std::mutex progress_mutex;
  int last_decile = -1;
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](int done, int total) {
    if (o.quiet) return;
    std::lock_guard lock(progress_mutex);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (tty) {
      err << "\rstudy: " << done << "/" << total << " (" << std::fixed << std::setprecision(1)
          << secs << " s)" << std::flush;
    } else if (done * 10 / total != last_decile) {
      last_decile = done * 10 / total;
      err << "study: " << done << "/" << total << " (" << std::fixed << std::setprecision(1)
          << secs << " s)\n";
    }
  };
  const std::vector<RunResult> results = runStudy(phantom, spec, progress);
  if (tty && !o.quiet) err << '\n';
  const double study_secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeStudy(results, o.out);
  if (o.plots) {
    std::string plot_error;
    if (!ctx.hooks.study_plots(results, o.out, &plot_error)) {
      err << "needlelab: plots: " << plot_error << '\n';
      return kExitUsage;
    }
    out << "plots written to " << o.out << "/plots\n";
  }
  int ok = 0;
  for (const RunResult& r : results) ok += r.success();
  out << studySummaryMarkdown(results) << '\n';
  out << "study: " << ok << " of " << results.size() << " runs reached the goal in " << std::fixed
      << std::setprecision(2) << study_secs << " s; written to " << o.out
      << " (summary.csv, summary.md, runs/)\n";
  return kExitOk;
}

}  // namespace

void defineStudy(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "study", "The 12-core biopsy study: every target × task × controller, run headless on all "
               "processor cores.");
  auto o = std::make_shared<StudyOptions>();
  addPhantomOption(*sub, o->phantom);
  sub->add_option("--out", o->out,
                  "output directory: summary.csv, summary.md, runs/<target>_<task>_<ctrl>.csv")
      ->type_name("DIR")
      ->required();
  auto* targets = sub->add_option("--targets", o->targets, "comma-separated target ids")
      ->type_name("LIST")
      ->default_str("all targets of the phantom");
  auto* tasks = sub->add_option("--tasks", o->tasks,
                  "path,point (path = path following, point = point stabilisation)")
      ->type_name("LIST")
      ->default_str("both");
  auto* controllers = sub->add_option("--controllers", o->controllers,
                  "comma-separated controllers: " + acceptedControllerNames() +
                      ". data: Broyden with regulated lateral steps; data-raw: unregulated; "
                      "mech+50 / mech-50: mechanics-based with every modulus ×1.5 / ×0.5; "
                      "-exact: the linearised model Jacobian")
      ->type_name("LIST")
      ->default_str("data,data-raw,mech+50,mech-50");
  sub->add_option("--jobs", o->jobs, "worker threads; results do not depend on it")
      ->type_name("N")
      ->default_str("the number of cores");
  sub->add_flag("--quiet", o->quiet, "no progress lines");
  sub->add_flag("--plots", o->plots,
                "also render each run's tip, input and error charts (offscreen) to "
                "DIR/plots/<target>_<task>_<controller>_{tip,inputs,error}.{png,svg}");
  sub->callback([o, targets, tasks, controllers, &ctx] {
    o->targets_given = targets->count() > 0;
    o->tasks_given = tasks->count() > 0;
    o->controllers_given = controllers->count() > 0;
    ctx.status = runStudyCommand(*o, ctx);
  });
}

}  // namespace needlelab::cli
