#include "io/monte_carlo_files.h"

#include <memory>

#include <algorithm>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/numbers.h"
#include "io/phantom_file.h"
#include "io/study_files.h"
#include "version.h"

namespace needlelab {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "needlelab-campaign";
constexpr int kVersion = 1;
constexpr const char* kFixedColumns[] = {
    "sample", "target", "task", "controller", "success", "steps", "final_err_mm",
    "lateral_err_mm", "pass_distance_mm", "hit", "p_base", "p_template", "min_stretch",
    "stop_reason"};
constexpr std::size_t kFixed = std::size(kFixedColumns);

const char* keepRunsName(MonteCarloSpec::KeepRuns k) {
  switch (k) {
    case MonteCarloSpec::KeepRuns::kFirst: return "first";
    case MonteCarloSpec::KeepRuns::kAll: return "all";
    case MonteCarloSpec::KeepRuns::kNone: return "none";
  }
  return "first";
}

std::string num(double v) { return shortestDecimal(v); }

std::string fixed(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

/// The study's controller settings as [[key, value], ...].
json settingsJson(const std::vector<std::pair<std::string, std::string>>& settings) {
  json out = json::array();
  for (const auto& [key, value] : settings) out.push_back({key, value});
  return out;
}

/// The campaign part of a manifest: everything that defines the results.
json campaignJson(const MonteCarloSpec& spec, const Phantom& phantom) {
  json tasks = json::array();
  for (Task t : spec.study.tasks) tasks.push_back(taskName(t));
  json targets = json::array();
  for (const Target& t : studyTargets(phantom, spec.study)) targets.push_back(t.id);
  return {{"targets", targets},
          {"tasks", tasks},
          {"controllers", spec.study.controllers},
          {"controller_settings", settingsJson(spec.study.settings)},
          {"samples", spec.samples},
          {"seed", spec.seed},
          {"vary", spec.vary},
          {"sensor", spec.sensor},
          {"filter", spec.filter},
          {"lesion_radius_mm", spec.lesion_radius_mm},
          {"core_length_mm", spec.core_length_mm},
          {"runs", keepRunsName(spec.runs)},
          {"phantom", phantomJson(phantom)}};
}

std::string runStem(const RunResult& r, int sample) {
  return runFileStem(r) + "_s" + std::to_string(sample);
}

}  // namespace

std::string samplesCsv(const MonteCarloResult& result) {
  std::ostringstream s;
  for (std::size_t i = 0; i < kFixed; ++i) s << (i ? "," : "") << kFixedColumns[i];
  for (const std::string& p : result.param_names) s << ',' << p;
  s << '\n';
  for (const SampleRow& r : result.rows) {
    s << r.sample << ',' << r.target << ',' << taskName(r.task) << ',' << r.controller << ','
      << (r.success ? 1 : 0) << ',' << r.steps << ',' << num(r.final_err_mm) << ','
      << num(r.lateral_err_mm) << ',' << num(r.pass_distance_mm) << ',' << (r.hit ? 1 : 0) << ','
      << num(r.p_base) << ',' << num(r.p_template) << ',' << num(r.min_stretch) << ','
      << stopReasonName(r.stop);
    for (double v : r.params) s << ',' << num(v);
    s << '\n';
  }
  return s.str();
}

void parseSamplesCsv(const std::string& text, const std::string& source,
                     std::vector<std::string>& param_names, std::vector<SampleRow>& rows,
                     const SampleRowDomain* domain) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) -> void {
    throw CampaignError(source + ":" + std::to_string(line_no) + ": " + what);
  };
  if (!std::getline(in, line)) fail("no header line");
  ++line_no;
  const std::vector<std::string> header = splitCsv(line);
  if (header.size() < kFixed) fail("not a samples.csv header");
  for (std::size_t i = 0; i < kFixed; ++i) {
    if (header[i] != kFixedColumns[i]) fail("column " + std::to_string(i + 1) + " is '" + header[i] + "', expected '" + kFixedColumns[i] + "'");
  }
  param_names.assign(header.begin() + kFixed, header.end());
  const std::size_t first_row = rows.size();
  std::vector<int> lines;  // of each row read here, with a domain
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> c = splitCsv(line);
    if (c.size() != header.size()) {
      fail("expected " + std::to_string(header.size()) + " fields, found " + std::to_string(c.size()));
    }
    auto number = [&](std::size_t i) {
      const std::optional<double> v = parseDecimal(c[i]);
      if (!v) fail("column '" + header[i] + "': '" + c[i] + "' is not a number");
      return *v;
    };
    auto integer = [&](std::size_t i) {
      const std::optional<int> v = parseInteger(c[i]);
      if (!v) fail("column '" + header[i] + "': '" + c[i] + "' is not an integer");
      return *v;
    };
    auto flag = [&](std::size_t i) {
      const int v = integer(i);
      if (v != 0 && v != 1) fail("column '" + header[i] + "': " + c[i] + " is not 0 or 1");
      return v == 1;
    };
    auto atLeastZero = [&](std::size_t i) {
      const double v = number(i);
      if (v < 0.0) fail("column '" + header[i] + "': " + c[i] + " is negative");
      return v;
    };
    SampleRow r;
    r.sample = integer(0);
    if (r.sample < 0) fail("column 'sample': " + c[0] + " is negative");
    r.target = integer(1);
    const std::optional<Task> task = taskFromName(c[2]);
    if (!task) fail("column 'task': '" + c[2] + "' is not path or point");
    r.task = *task;
    r.controller = c[3];
    r.success = flag(4);
    r.steps = integer(5);
    if (r.steps < 0) fail("column 'steps': " + c[5] + " is negative");
    r.final_err_mm = atLeastZero(6);
    r.lateral_err_mm = number(7);
    r.pass_distance_mm = atLeastZero(8);
    r.hit = flag(9);
    r.p_base = atLeastZero(10);
    r.p_template = atLeastZero(11);
    r.min_stretch = number(12);
    if (r.min_stretch < 0.0 || r.min_stretch > 1.0) {
      fail("column 'min_stretch': " + c[12] + " is outside [0, 1]");
    }
    const std::optional<StopReason> stop = stopReasonFromName(c[13]);
    if (!stop) fail("column 'stop_reason': unknown stop reason '" + c[13] + "'");
    r.stop = *stop;
    if (r.success != (r.stop == StopReason::kGoalReached)) {
      fail("column 'success': " + c[4] + " contradicts stop_reason '" + c[13] + "'");
    }
    for (std::size_t i = kFixed; i < c.size(); ++i) r.params.push_back(number(i));
    if (domain) {
      const auto has = [](const auto& list, const auto& item) {
        return std::find(list.begin(), list.end(), item) != list.end();
      };
      if (r.sample >= domain->samples) {
        fail("column 'sample': " + c[0] + " is not below the campaign's " +
             std::to_string(domain->samples) + " samples");
      }
      if (r.sample % domain->shard_count != domain->shard_index) {
        fail("column 'sample': sample " + c[0] + " does not belong to shard " +
             std::to_string(domain->shard_index) + "/" + std::to_string(domain->shard_count));
      }
      if (!has(domain->targets, r.target))
        fail("column 'target': " + c[1] + " is not a target of the campaign");
      if (!has(domain->tasks, r.task))
        fail("column 'task': '" + c[2] + "' is not a task of the campaign");
      if (!has(domain->controllers, r.controller)) {
        fail("column 'controller': '" + c[3] + "' is not a controller of the campaign");
      }
      if (r.hit != (r.pass_distance_mm <= domain->lesion_radius_mm)) {
        fail("column 'hit': " + c[9] + " contradicts pass_distance_mm " + c[8] +
             " and the lesion radius " + num(domain->lesion_radius_mm) + " mm");
      }
      lines.push_back(line_no);
    }
    rows.push_back(std::move(r));
  }
  // No run twice: sorted by run, neighbours differ (the lines name both).
  if (domain && rows.size() > first_row + 1) {
    std::vector<std::size_t> order(rows.size() - first_row);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto key = [&](std::size_t i) {
      const SampleRow& r = rows[first_row + i];
      return std::tie(r.target, r.task, r.controller, r.sample);
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    for (std::size_t k = 1; k < order.size(); ++k) {
      if (key(order[k - 1]) == key(order[k])) {
        const SampleRow& r = rows[first_row + order[k]];
        const auto [a, b] = std::minmax(lines[order[k - 1]], lines[order[k]]);
        line_no = b;
        fail("the run of sample " + std::to_string(r.sample) + ", target " +
             std::to_string(r.target) + ", " + taskName(r.task) + ", " + r.controller +
             " is also on line " + std::to_string(a));
      }
    }
  }
}

std::string sampleSummaryCsv(const std::vector<SampleSummary>& summary) {
  std::ostringstream s;
  s << "target,depth_mm,task,controller,n,success_rate,hit_rate,pass_distance_p50_mm,"
       "pass_distance_p95_mm,final_err_p95_mm,p_base_p50,p_base_p95,p_template_p50,"
       "p_template_p95,min_stretch_p05\n";
  s << std::setprecision(8);
  for (const SampleSummary& r : summary) {
    s << r.target << ',' << r.depth_mm << ',' << taskName(r.task) << ',' << r.controller << ','
      << r.n << ',' << r.success_rate << ',' << r.hit_rate << ',' << r.pass_distance_p50_mm << ','
      << r.pass_distance_p95_mm << ',' << r.final_err_p95_mm << ',' << r.p_base_p50 << ','
      << r.p_base_p95 << ',' << r.p_template_p50 << ',' << r.p_template_p95 << ','
      << r.min_stretch_p05 << '\n';
  }
  return s.str();
}

std::string sampleSummaryMarkdown(const std::vector<SampleSummary>& summary, const MonteCarloSpec& spec) {
  std::ostringstream s;
  s << "Monte-Carlo study: " << spec.samples << " samples, seed " << spec.seed << ", tissue "
    << spec.vary << ", sensor " << spec.sensor << ", filter " << spec.filter
    << "; a hit is a biopsy core of " << fixed(spec.core_length_mm, 0)
    << " mm passing within " << fixed(spec.lesion_radius_mm, 1)
    << " mm of the target. Rates in %, distances in mm, P in % of the depth; p50/p95: median "
       "and 95th percentile.\n\n";
  s << "| Target | Depth [mm] | Task | Controller | n | Success | Hit | Pass p50 | Pass p95 | "
       "Error p95 | P base p50 / p95 | P template p50 / p95 | λ min p5 |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SampleSummary& r : summary) {
    s << "| " << r.target << " | " << fixed(r.depth_mm, 2) << " | " << taskName(r.task) << " | "
      << r.controller << " | " << r.n << " | " << fixed(100.0 * r.success_rate, 1) << " | "
      << fixed(100.0 * r.hit_rate, 1) << " | " << fixed(r.pass_distance_p50_mm, 2) << " | "
      << fixed(r.pass_distance_p95_mm, 2) << " | " << fixed(r.final_err_p95_mm, 2) << " | "
      << fixed(r.p_base_p50, 2) << " / " << fixed(r.p_base_p95, 2) << " | "
      << fixed(r.p_template_p50, 2) << " / " << fixed(r.p_template_p95, 2) << " | "
      << fixed(r.min_stretch_p05, 3) << " |\n";
  }
  return s.str();
}

std::string campaignManifest(const MonteCarloSpec& spec, const Phantom& phantom,
                             const std::string& phantom_file) {
  json m = {{"format", kFormat},
            {"version", kVersion},
            {"needlelab_version", needlelabVersion()},
            {"campaign", campaignJson(spec, phantom)},
            {"phantom_file", phantom_file},
            {"shard", {{"index", spec.shard_index}, {"count", spec.shard_count}}}};
  return m.dump(2) + "\n";
}

void writeMonteCarlo(const MonteCarloResult& result, const MonteCarloSpec& spec,
                     const Phantom& phantom, const std::string& phantom_file,
                     const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "runs");
  writeFileAtomically(dir / "manifest.json", campaignManifest(spec, phantom, phantom_file));
  writeFileAtomically(dir / "samples.csv", samplesCsv(result));
  if (spec.shard_count == 1) {
    const std::vector<SampleSummary> summary = summarizeSamples(result);
    writeFileAtomically(dir / "summary.csv", sampleSummaryCsv(summary));
    writeFileAtomically(dir / "summary.md", sampleSummaryMarkdown(summary, spec));
  }
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    writeRunFiles(result.runs[i], dir / "runs" / (runStem(result.runs[i], result.run_samples[i]) + ".csv"),
                  true);
  }
}

int mergeShards(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  if (shards.empty()) throw CampaignError("merge: no shard directories given");
  // The output checked before any work: never one of the shards (nor inside one, nor holding
  // one), and replaced as a whole at the end.
  std::vector<NamedPath> inputs;
  for (const fs::path& dir : shards) inputs.push_back({"a shard", dir});
  std::unique_ptr<StagedDirectory> staged;
  try {
    checkOutputSpareInputs("merge: --out", out, inputs);
    staged = std::make_unique<StagedDirectory>(out);
  } catch (const std::exception& e) {
    throw CampaignError(std::string(e.what()).rfind("merge", 0) == 0 ? e.what()
                                                                     : "merge: --out: " + std::string(e.what()));
  }
  // Manifests: one campaign, every shard once.
  json first;
  std::map<int, fs::path> by_index;
  int count = 0;
  for (const fs::path& dir : shards) {
    const std::string file = (dir / "manifest.json").string();
    const JsonFields<CampaignError> f(file);
    json m;
    try {
      m = f.parse(readFile(dir / "manifest.json"));
    } catch (const std::runtime_error& e) {
      throw CampaignError(std::string(e.what()) + " (is " + dir.string() + " a shard directory?)");
    }
    if (f.string(m, "", "format") != kFormat) f.fail("format", "not a NeedleLab campaign manifest");
    (void)f.formatVersion(m, "version", kVersion, 1);
    const json& shard = f.object(f.member(m, "", "shard"), "shard");
    const int index = f.integer(shard, "shard", "index");
    const int n = f.integer(shard, "shard", "count");
    if (first.is_null()) {
      first = m;
      count = n;
    } else {
      for (const char* key : {"needlelab_version", "campaign"}) {
        if (m[key] != first[key]) {
          std::string what = key;
          if (std::string(key) == "campaign") {
            for (auto it = first["campaign"].begin(); it != first["campaign"].end(); ++it) {
              if (m["campaign"][it.key()] != it.value()) {
                what = "campaign." + it.key() + " (" + it.value().dump().substr(0, 40) + " against " +
                       m["campaign"][it.key()].dump().substr(0, 40) + ")";
                break;
              }
            }
          }
          throw CampaignError("merge: " + dir.string() + " is a shard of another campaign: " + what +
                              " differs from " + shards.front().string());
        }
      }
      if (n != count) {
        throw CampaignError("merge: " + dir.string() + " is shard " + std::to_string(index) + "/" +
                            std::to_string(n) + ", the others are of " + std::to_string(count));
      }
    }
    if (index < 0 || index >= n) f.fail("shard.index", "not in [0, " + std::to_string(n) + ")");
    if (!by_index.emplace(index, dir).second) {
      throw CampaignError("merge: shard " + std::to_string(index) + "/" + std::to_string(n) +
                          " is given twice (" + by_index.at(index).string() + ", " + dir.string() + ")");
    }
  }
  for (int k = 0; k < count; ++k) {
    if (!by_index.count(k)) {
      throw CampaignError("merge: shard " + std::to_string(k) + "/" + std::to_string(count) +
                          " is missing (" + std::to_string(by_index.size()) + " of " +
                          std::to_string(count) + " given)");
    }
  }

  // The campaign's spec and phantom, from the manifest.
  const json& c = first["campaign"];
  MonteCarloSpec spec;
  spec.study.tasks.clear();
  for (const auto& t : c["tasks"]) spec.study.tasks.push_back(*taskFromName(t.get<std::string>()));
  spec.study.controllers = c["controllers"].get<std::vector<std::string>>();
  spec.study.target_ids = c["targets"].get<std::vector<int>>();
  if (c.contains("controller_settings")) {
    for (const auto& kv : c["controller_settings"]) {
      spec.study.settings.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
    }
  }
  spec.samples = c["samples"].get<int>();
  spec.seed = c["seed"].get<std::uint64_t>();
  spec.vary = c["vary"].get<std::string>();
  spec.sensor = c["sensor"].get<std::string>();
  spec.filter = c["filter"].get<std::string>();
  spec.lesion_radius_mm = c["lesion_radius_mm"].get<double>();
  spec.core_length_mm = c["core_length_mm"].get<double>();
  const std::string runs = c["runs"].get<std::string>();
  spec.runs = runs == "all" ? MonteCarloSpec::KeepRuns::kAll
              : runs == "none" ? MonteCarloSpec::KeepRuns::kNone : MonteCarloSpec::KeepRuns::kFirst;
  Phantom phantom;
  try {
    phantom = phantomFromJson(c["phantom"], (shards.front() / "manifest.json").string(), "campaign.phantom.");
  } catch (const PhantomError& e) {
    throw CampaignError(e.what());
  }

  // Rows of every shard, each checked as any input (and to belong to it), in the campaign's
  // order.
  const std::vector<Target> targets = studyTargets(phantom, spec.study);
  SampleRowDomain domain;
  domain.samples = spec.samples;
  for (const Target& t : targets) domain.targets.push_back(t.id);
  domain.tasks = spec.study.tasks;
  domain.controllers = spec.study.controllers;
  domain.lesion_radius_mm = spec.lesion_radius_mm;
  domain.shard_count = count;
  MonteCarloResult result;
  for (const auto& [index, dir] : by_index) {
    std::vector<std::string> names;
    std::vector<SampleRow> rows;
    domain.shard_index = index;
    try {
      parseSamplesCsv(readFile(dir / "samples.csv", kMaxSamplesCsvBytes),
                      (dir / "samples.csv").string(), names, rows, &domain);
    } catch (const CampaignError& e) {
      throw CampaignError(std::string("merge: ") + e.what());
    }
    if (index == 0) {
      result.param_names = names;
    } else if (names != result.param_names) {
      throw CampaignError("merge: " + (dir / "samples.csv").string() + ": its parameter columns differ");
    }
    result.rows.insert(result.rows.end(), rows.begin(), rows.end());
  }
  auto position = [](const auto& list, const auto& item) {
    return static_cast<int>(std::find(list.begin(), list.end(), item) - list.begin());
  };
  std::vector<int> target_order;
  for (const Target& t : targets) target_order.push_back(t.id);
  std::stable_sort(result.rows.begin(), result.rows.end(), [&](const SampleRow& a, const SampleRow& b) {
    const auto key = [&](const SampleRow& r) {
      return std::tuple(position(target_order, r.target), position(spec.study.tasks, r.task),
                        position(spec.study.controllers, r.controller), r.sample);
    };
    return key(a) < key(b);
  });
  const std::size_t expected = targets.size() * spec.study.tasks.size() *
                               spec.study.controllers.size() * static_cast<std::size_t>(spec.samples);
  if (result.rows.size() != expected) {
    throw CampaignError("merge: the shards hold " + std::to_string(result.rows.size()) +
                        " sample runs, the campaign has " + std::to_string(expected) +
                        " (a shard was cancelled or is incomplete)");
  }
  for (const Target& t : targets) {
    TargetPlan p;
    p.target = t;
    result.plans.push_back(p);
  }

  // Write what the unsharded run writes, into the staged directory, then put it in place.
  const fs::path& dir_out = staged->path();
  fs::create_directories(dir_out / "runs");
  spec.shard_index = 0;
  spec.shard_count = 1;
  writeFileAtomically(dir_out / "manifest.json",
                      campaignManifest(spec, phantom, first["phantom_file"].get<std::string>()));
  writeFileAtomically(dir_out / "samples.csv", samplesCsv(result));
  const std::vector<SampleSummary> summary = summarizeSamples(result);
  writeFileAtomically(dir_out / "summary.csv", sampleSummaryCsv(summary));
  writeFileAtomically(dir_out / "summary.md", sampleSummaryMarkdown(summary, spec));
  for (const auto& [index, dir] : by_index) {
    if (!fs::is_directory(dir / "runs")) continue;
    for (const auto& e : fs::directory_iterator(dir / "runs")) {
      writeFileAtomically(dir_out / "runs" / e.path().filename(), readFile(e.path(), kMaxCsvBytes));
    }
  }
  staged->commit();
  return static_cast<int>(result.rows.size());
}

}  // namespace needlelab
