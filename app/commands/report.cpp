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
  std::string phantom, session, out, controller, margin, jobs;
};

int runReportCommand(const ReportOptions& o, CommandContext& ctx) {
  if (!ctx.hooks.plan_report) throw UsageError("this build has no PDF renderer");
  if (!o.phantom.empty() && !o.session.empty()) throw UsageError("report: give --phantom or --session, not both");
  const std::filesystem::path pdf(o.out);
  if (pdf.extension() != ".pdf") throw UsageError("--out: '" + o.out + "' is not a .pdf file");
  const double margin = o.margin.empty() ? kDefaultOrganMarginMm : decimalOption("--margin", o.margin);
  if (margin < 0.0 || margin > 100.0) throw UsageError("--margin: must lie in [0, 100] mm");
  const int jobs = o.jobs.empty() ? 0 : integerOption("--jobs", o.jobs, 1);
  // The session's phantom and controller, or a phantom file (the bundled one by default).
  std::string source = o.session;
  Phantom phantom;
  std::string controller = o.controller;
  if (!o.session.empty()) {
    const Session s = loadSession(o.session);
    phantom = s.phantom;
    if (controller.empty()) controller = controllerName(s.controller);
  } else {
    source = o.phantom.empty() ? defaultPhantom() : o.phantom;
    phantom = loadPhantom(source);
  }
  if (controller.empty()) controller = "data";
  PlanReport report;
  try {
    report = makePlanReport(phantom, controller, margin, jobs);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("report: ") + e.what());
  }
  if (const auto parent = pdf.parent_path(); !parent.empty()) std::filesystem::create_directories(parent);
  const std::filesystem::path csv = std::filesystem::path(pdf).replace_extension(".csv");
  // The PDF first: if it cannot be written, no new plan.csv stands beside an old PDF.
  std::string error;
  if (!ctx.hooks.plan_report(report, phantom, source, o.out, &error)) {
    ctx.err << "needlelab: report: " << error << '\n';
    return kExitUsage;
  }
  writeFileAtomically(csv, planReportCsv(report));
  int warned = 0;
  for (const PlanReportRow& r : report.rows) warned += !r.check.warnings.empty();
  ctx.out << "plan report of " << report.rows.size() << " targets (" << warned
          << " with warnings; controller " << controller << ") written to " << o.out << " and "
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
  sub->add_option("--session", o->session, "a session file: its phantom and controller")->type_name("FILE");
  sub->add_option("--out", o->out, "the PDF to write; plan.csv goes beside it (same name, .csv)")
      ->type_name("FILE.pdf")
      ->required();
  sub->add_option("--controller", o->controller, "the controller whose effort is reported: " + acceptedControllerNames())
      ->type_name("NAME")
      ->default_str("the session's, else data");
  sub->add_option("--margin", o->margin, "warn when a planned path passes this close to an organ at risk")
      ->type_name("MM")
      ->default_str("2");
  sub->add_option("--jobs", o->jobs, "worker threads")->type_name("N")->default_str("the number of cores");
  sub->callback([o, &ctx] { ctx.status = runReportCommand(*o, ctx); });
}

}  // namespace needlelab::cli
