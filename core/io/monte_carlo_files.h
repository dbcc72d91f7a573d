#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/monte_carlo.h"

namespace needlelab {

/// A campaign directory or shard that cannot be used; what() names the file and the reason.
class CampaignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// samples.csv: one row per sample run, numbers in their shortest exact decimal form (so
/// that reading them back gives the same doubles and a merge gives the same summary).
[[nodiscard]] std::string samplesCsv(const MonteCarloResult& result);
/// What the rows of one campaign's shard may hold (its manifest's samples, targets, tasks,
/// controllers, lesion radius and shard), for parseSamplesCsv.
struct SampleRowDomain {
  int samples = 0;
  std::vector<int> targets;
  std::vector<Task> tasks;
  std::vector<std::string> controllers;
  double lesion_radius_mm = 0.0;
  int shard_index = 0, shard_count = 1;
};

/// Reads samples.csv back (param names and rows); throws CampaignError "file:line: column
/// 'name': why". Every row is checked as any input is: flags 0 or 1, counts, distances,
/// efforts and errors not negative, λ in [0, 1], success agreeing with the stop reason; with
/// a domain also the sample (of this shard), target, task and controller, the hit against
/// the lesion radius, and no run twice.
void parseSamplesCsv(const std::string& text, const std::string& source,
                     std::vector<std::string>& param_names, std::vector<SampleRow>& rows,
                     const SampleRowDomain* domain = nullptr);

/// summary.csv and summary.md of a campaign.
[[nodiscard]] std::string sampleSummaryCsv(const std::vector<SampleSummary>& summary);
[[nodiscard]] std::string sampleSummaryMarkdown(const std::vector<SampleSummary>& summary,
                                                const MonteCarloSpec& spec);

/// manifest.json: the campaign's every setting, its phantom, the NeedleLab version and the
/// shard, so that a merge can tell shards of one campaign from another.
[[nodiscard]] std::string campaignManifest(const MonteCarloSpec& spec, const Phantom& phantom,
                                           const std::string& phantom_file);

/// Writes manifest.json, samples.csv and runs/<target>_<task>_<controller>_s<k>.csv (with
/// measurements and estimates), and, for a whole campaign (one shard of one),
/// summary.csv and summary.md. Every file atomically.
void writeMonteCarlo(const MonteCarloResult& result, const MonteCarloSpec& spec,
                     const Phantom& phantom, const std::string& phantom_file,
                     const std::filesystem::path& dir);

/// Merges the shard directories of one campaign into `out`: refuses shards whose manifests
/// differ in anything but the shard index, a shard given twice and a missing one; writes
/// what the unsharded run writes (manifest, samples, summary, runs) byte for byte.
/// Returns the number of rows. Throws CampaignError.
int mergeShards(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out);

}  // namespace needlelab
