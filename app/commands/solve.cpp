#include <memory>

#include "command.h"
#include "commands/tip_report.h"

namespace needlelab::cli {

void addInsertOptions(CLI::App& sub, InsertOptions& o);

void defineSolve(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "solve", "Insert straight as `insert` does, then move base and template laterally and "
               "solve.");
  auto o = std::make_shared<InsertOptions>();
  addInsertOptions(*sub, *o);
  sub->add_option("--base-y", o->base_y,
                  "lateral base position at the depth, mm, within ±100 and at most 0.2 × the "
                  "needle length from --y-entry (small deflection)")
      ->type_name("MM")
      ->required();
  sub->add_option("--template-y", o->template_y,
                  "lateral template position at the depth, mm, within ±100 and at most 0.2 × "
                  "the needle length from --y-entry (small deflection)")
      ->type_name("MM")
      ->required();
  sub->callback([o, &ctx] { ctx.status = runInsertion(*o, true, ctx.out, ctx.err); });
}

}  // namespace needlelab::cli
