#include <memory>

#include "command.h"
#include "io/run_csv.h"
#include "io/study_files.h"

namespace needlelab::cli {

namespace {

struct PlotOptions {
  std::vector<std::string> runs;
  std::string out, chart = "tip", size = "900x600", dpi = "96", font_pt = "8";
  bool no_legend = false, transparent = false;
};

int runPlotCommand(const PlotOptions& o, CommandContext& ctx) {
  if (!ctx.hooks.run_plot) throw UsageError("this build has no charts to draw");
  if (o.runs.empty()) throw UsageError("plot: give one or more run CSV files");
  std::vector<NamedPath> inputs;
  for (const std::string& f : o.runs) {
    inputs.push_back({"a run CSV", f});
    inputs.push_back({"a run's metadata", runMetadataPath(f)});
  }
  checkOutputFileOption("--out", o.out, {".png", ".svg", ".pdf"}, inputs);
  PlotRequest r;
  r.out = o.out;
  r.chart = o.chart;
  r.size = o.size;
  r.dpi = decimalOption("--dpi", o.dpi);
  r.font_pt = decimalOption("--font-pt", o.font_pt);
  r.legend = !o.no_legend;
  r.background = !o.transparent;
  for (const std::string& f : o.runs) {
    try {
      r.runs.push_back(readRunFile(f).run);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }
  return ctx.hooks.run_plot(r);
}

}  // namespace

void definePlot(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "plot", "Draw one of the window's charts of run CSV files (a study's runs/*.csv, File → Export "
              "run), overlaid, into a PNG, SVG or PDF figure: sized in mm or px, at a DPI and type size, "
              "every legend entry whole.");
  auto o = std::make_shared<PlotOptions>();
  sub->add_option("runs", o->runs, "run CSV files (their .meta.json beside them name the runs)")
      ->type_name("RUN.csv")
      ->required();
  sub->add_option("--out", o->out, "the figure to write, by its suffix")->type_name("FILE.(png|svg|pdf)")->required();
  sub->add_option("--chart", o->chart, "which chart: tip, inputs, error, cond (conditioning), limits")
      ->type_name("NAME")
      ->default_str("tip");
  sub->add_option("--size", o->size, "the figure's size: pixels (900x600), mm (180x120mm) or inches (7x5in)")
      ->type_name("WxH")
      ->default_str("900x600");
  sub->add_option("--dpi", o->dpi, "pixels per inch of a PNG and of a size in pixels")->type_name("N")->default_str("96");
  sub->add_option("--font-pt", o->font_pt, "type size of labels and legend (the title 1.1x)")
      ->type_name("P")
      ->default_str("8");
  sub->add_flag("--no-legend", o->no_legend, "leave the legend out");
  sub->add_flag("--transparent", o->transparent, "no white background (PNG, SVG)");
  sub->callback([o, &ctx] { ctx.status = runPlotCommand(*o, ctx); });
}

}  // namespace needlelab::cli
