#include <memory>

#include "command.h"
#include "commands/tip_report.h"

namespace needlelab::cli {

/// Options of insert and solve, shared with solve.cpp.
void addInsertOptions(CLI::App& sub, InsertOptions& o) {
  addPhantomOption(sub, o.phantom);
  sub.add_option("--depth", o.depth, "tip depth below the skin, mm")->type_name("MM")->required();
  sub.add_option("--y-entry", o.y_entry,
                 "lateral entry offset of base and template, mm, within ±100 (the model's lateral "
                 "range)")
      ->type_name("MM")
      ->default_str("0");
  sub.add_option("--bevel-flips", o.bevel_flips,
                 "tip depths (mm, ascending, comma-separated) at which the bevel turns by 180°: "
                 "contact points placed from there on are offset to the other side (MODEL.md §5)")
      ->type_name("D1,D2,...");
  sub.add_option("--bevel-duty", o.bevel_duty,
                 "fraction in [0, 1] of the contact points placed with the bevel turned, spread "
                 "evenly by error diffusion (0.5 alternates; default 0)")
      ->type_name("F");
  sub.add_flag("--json", o.json,
               "print one JSON object: tip.x_mm, tip.y_mm, tip.slope, min_stretch, converged, "
               "inputs, reactions, solver counts, bevel (flips, orientation at the tip), warnings (where the result leaves the "
               "small-deflection model)");
  sub.add_option("--shape-csv", o.shape_csv,
                 "write the needle shape at the nodes: x_mm,y_mm,slope,rest_y_mm,force_n_per_mm,"
                 "stretch (rest_y_mm empty where no tissue has been cut)")
      ->type_name("FILE");
}

void defineInsert(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "insert", "Straight insertion from the skin to the depth, base and template held at the "
                "entry offset.");
  auto o = std::make_shared<InsertOptions>();
  addInsertOptions(*sub, *o);
  sub->callback([o, &ctx] { ctx.status = runInsertion(*o, false, ctx.out, ctx.err); });
}

}  // namespace needlelab::cli
