#include <filesystem>
#include <memory>
#include <ostream>

#include "command.h"
#include "io/monte_carlo_files.h"

namespace needlelab::cli {

namespace {

struct MergeOptions {
  std::string out;
  std::vector<std::string> shards;
};

}  // namespace

void defineMerge(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "merge", "Merge the shard directories of one Monte-Carlo campaign (study --samples … "
               "--shard K/N) into what the unsharded run writes.");
  auto o = std::make_shared<MergeOptions>();
  sub->add_option("--out", o->out, "the merged campaign directory")->type_name("DIR")->required();
  sub->add_option("shards", o->shards, "every shard directory of the campaign")
      ->type_name("SHARD")
      ->required();
  sub->callback([o, &ctx] {
    if (o->out.empty()) throw UsageError("--out: give a directory");
    std::vector<std::filesystem::path> shards(o->shards.begin(), o->shards.end());
    const int rows = mergeShards(shards, o->out);
    ctx.out << "merged " << shards.size() << " shards, " << rows << " sample runs, into " << o->out
            << " (manifest.json, samples.csv, summary.csv, summary.md, runs/)\n";
    ctx.status = kExitOk;
  });
}

}  // namespace needlelab::cli
