// `needlelab report`: the plan report of a phantom or a session, as a PDF (the window's
// renderer) and plan.csv beside it.

#include <filesystem>
#include <memory>
#include <ostream>

#include "command.h"
#include "control/registry.h"
#include "io/atomic_file.h"
#include "io/numbers.h"
#include "io/phantom_file.h"
#include "io/plan_report_csv.h"
#include "io/session_file.h"
#include "study/plan_report.h"

namespace needlelab::cli {

namespace {

struct ReportOptions {
  std::string phantom, session, out, controller, margin, jobs, entry;
};

int runReportCommand(const ReportOptions& o, CommandContext& ctx) {
  if (!ctx.hooks.plan_report) throw UsageError("this build has no PDF renderer");
  if (!o.phantom.empty() && !o.session.empty()) throw UsageError("report: give --phantom or --session, not both");
  const std::filesystem::path pdf(o.out);
  const std::filesystem::path csv = std::filesystem::path(pdf).replace_extension(".csv");
  const double margin = o.margin.empty() ? kDefaultOrganMarginMm : decimalOption("--margin", o.margin);
  if (margin < 0.0 || margin > 100.0) throw UsageError("--margin: must lie in [0, 100] mm");
  const int jobs = o.jobs.empty() ? 0 : integerOption("--jobs", o.jobs, 1);
  // The session's phantom and controller, or a phantom file (the bundled one by default).
  // A session's controller is taken whole (every setting, its sensor and filter), as the
  // window runs it; --controller names one with its defaults instead.
  std::string source = o.session;
  Phantom phantom;
  ControllerSettings controller = controllerByName("data");
  if (!o.session.empty()) {
    const Session s = loadSession(o.session);
    phantom = s.phantom;
    controller = s.controller;
  } else {
    source = o.phantom.empty() ? defaultPhantom() : o.phantom;
    phantom = loadPhantom(source);
  }
  applyEntryOption(o.entry, phantom);
  // Both outputs checked before any work or writing: names, directories, and that neither
  // is an input (the phantom or session, its slice image).
  std::vector<NamedPath> inputs{{o.session.empty() ? "--phantom" : "--session", source}};
  if (phantom.background) inputs.push_back({"the slice image", phantom.background->file});
  checkOutputFileOption("--out", pdf, {".pdf"}, inputs);
  try {
    checkOutputSpareInputs("--out (its CSV)", csv, inputs);
    if (std::filesystem::is_directory(csv)) {
      throw std::invalid_argument("--out: the plan CSV beside it, " + csv.string() + ", is a directory");
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  PlanReport report;
  try {
    if (!o.controller.empty()) controller = controllerByName(o.controller);
    report = makePlanReport(phantom, controller, margin, jobs);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("report: ") + e.what());
  }
  std::string error, bytes;
  if (!ctx.hooks.plan_report(report, phantom, source, &bytes, &error)) {
    ctx.err << "needlelab: report: " << error << '\n';
    return kExitUsage;
  }
  // The PDF and its CSV together: both replaced, or (a full disk, a refused path) neither.
  const std::string table = planReportCsv(report);
  const FileContent files[] = {{pdf, bytes}, {csv, table}};
  writeFilesAtomically(files);
  int warned = 0;
  for (const PlanReportRow& r : report.rows) warned += !r.check.warnings.empty();
  ctx.out << "plan report of " << report.rows.size() << " targets (" << warned
          << " with warnings; controller " << report.controller_name << ") written to " << o.out << " and "
          << csv.string() << '\n';
  return kExitOk;
}

}  // namespace

void defineReport(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "report", "The plan report of a phantom or a session: a PDF with the slice and one row per "
                "target (template hole, entry, deflection, effort and stretch of the controller on "
                "both tasks, warnings near organs at risk), and the same rows as CSV beside it.");
  auto o = std::make_shared<ReportOptions>();
  addPhantomOption(*sub, o->phantom);
  addEntryOption(*sub, o->entry);
  sub->add_option("--session", o->session,
                  "a session file: its phantom and its controller with every setting (constraints, sensor, filter)")
      ->type_name("FILE");
  sub->add_option("--out", o->out, "the PDF to write; plan.csv goes beside it (same name, .csv)")
      ->type_name("FILE.pdf")
      ->required();
  sub->add_option("--controller", o->controller,
                  "the controller whose effort is reported, with its defaults (instead of the session's): " +
                      acceptedControllerNames())
      ->type_name("NAME")
      ->default_str("the session's, else data");
  sub->add_option("--margin", o->margin, "warn when a planned path passes this close to an organ at risk")
      ->type_name("MM")
      ->default_str("2");
  sub->add_option("--jobs", o->jobs, "worker threads")->type_name("N")->default_str("the number of cores");
  sub->callback([o, &ctx] { ctx.status = runReportCommand(*o, ctx); });
}

}  // namespace needlelab::cli
