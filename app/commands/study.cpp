#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <ostream>
#include <tuple>

#include "command.h"
#include "control/registry.h"
#include "control/sensor.h"
#include "control/tip_filter.h"
#include "io/atomic_file.h"
#include "io/monte_carlo_files.h"
#include "io/numbers.h"
#include "io/phantom_file.h"
#include "io/study_files.h"
#include "study/monte_carlo.h"
#include "study/study.h"
#include "study/variation.h"

namespace needlelab::cli {

namespace {

struct StudyOptions {
  std::string phantom, out, targets, tasks, controllers, jobs, entry;
  bool quiet = false, plots = false;
  bool targets_given = false, tasks_given = false, controllers_given = false;
  // Monte-Carlo options: all but --samples need it.
  std::string samples, seed = "1", vary = "none", sensor = "ideal", filter = "none",
              lesion_radius = "5", core_length = "20", shard = "0/1", runs = "first";
  std::vector<std::string> campaign_options_given;  // the ones given besides --samples
  // The law's options, applied to every controller: (option, setting key, text), in order.
  std::vector<std::tuple<std::string, std::string, std::string>> law;
  std::vector<std::string> set;  // --set KEY=VALUE
};

/// The study's options that are controller settings: option name and settings key.
struct LawOption {
  const char* option;
  const char* key;
  const char* type;
  const char* help;
};
constexpr LawOption kLawOptions[] = {
    {"--inputs", "inputs", "LIST",
     "inputs the controllers move, any of insert,base,template (default all); the others stay put"},
    {"--outputs", "outputs", "LIST", "tip outputs they steer, any of x,y,slope (default all)"},
    {"--redundancy", "redundancy", "R",
     "more inputs than outputs: min-norm (default), min-effort (pull base and template back in "
     "the null space), max-stretch (raise the model's minimum stretch; mechanics-based)"},
    {"--base-budget", "base_budget_mm", "MM", "|y_base − y_base(0)| never exceeds this (a QP per step)"},
    {"--template-budget", "template_budget_mm", "MM",
     "|y_template − y_template(0)| never exceeds this (a QP per step)"},
    {"--min-stretch", "min_stretch", "L",
     "each step keeps the model's predicted minimum tissue stretch ≥ L (mechanics-based "
     "controllers; a QP per step; the run stops as infeasible when no step can)"},
    {"--target-sensor", "target_sensor", "SPEC",
     "how the controllers see the target: ideal (default: where it is, moved with its tissue) "
     "or ultrasound:S (observed with S mm of noise each step; they aim at the running "
     "estimate)"},
};

/// "K/N" of --shard.
void parseShard(const std::string& text, int& index, int& count) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw UsageError("--shard: '" + text + "' is not K/N");
  index = integerOption("--shard", text.substr(0, slash), 0);
  count = integerOption("--shard", text.substr(slash + 1), 1);
  if (index >= count) {
    throw UsageError("--shard: " + text + " is not a shard (K/N needs 0 <= K < N)");
  }
}

/// The output directory, checked before any work (so that a typo does not cost a whole
/// study): written as a whole and put in place of the old one at the end (StagedDirectory).
std::unique_ptr<StagedDirectory> stagedOutput(const std::string& out, const std::string& phantom_file) {
  try {
    checkOutputSpareInputs("--out", out, {{"--phantom", phantom_file}});
    return std::make_unique<StagedDirectory>(out);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw UsageError(what.rfind("--out", 0) == 0 ? what : "--out: " + what);
  }
}

/// A progress line: live on a terminal, every 10 % otherwise.
struct Progress {
  Progress(std::ostream& e, bool q, const char* w) : err(e), quiet(q), what(w) {}
  std::ostream& err;
  bool quiet;
  const char* what;
  bool tty = isatty(STDERR_FILENO) == 1;
  std::mutex mutex;
  int last_decile = -1;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  void operator()(int done, int total) {
    if (quiet) return;
    std::lock_guard lock(mutex);
    const double secs = seconds();
    if (tty) {
      err << '\r' << what << ": " << done << "/" << total << " (" << std::fixed
          << std::setprecision(1) << secs << " s)" << std::flush;
    } else if (done * 10 / total != last_decile) {
      last_decile = done * 10 / total;
      err << what << ": " << done << "/" << total << " (" << std::fixed << std::setprecision(1)
          << secs << " s)\n";
    }
  }
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void end() {
    if (tty && !quiet) err << '\n';
  }
};

int runCampaign(const StudyOptions& o, const StudySpec& study, const Phantom& phantom,
                const std::string& file, CommandContext& ctx) {
  MonteCarloSpec spec;
  spec.study = study;
  spec.samples = integerOption("--samples", o.samples, 1);
  const std::optional<unsigned long long> seed = parseUnsigned64(o.seed);
  if (!seed) throw UsageError("--seed: '" + o.seed + "' is not a non-negative decimal integer");
  spec.seed = *seed;
  spec.vary = o.vary;
  spec.sensor = o.sensor;
  spec.filter = o.filter;
  spec.lesion_radius_mm = decimalOption("--lesion-radius", o.lesion_radius);
  spec.core_length_mm = decimalOption("--core-length", o.core_length);
  parseShard(o.shard, spec.shard_index, spec.shard_count);
  if (o.runs == "first") {
    spec.runs = MonteCarloSpec::KeepRuns::kFirst;
  } else if (o.runs == "all") {
    spec.runs = MonteCarloSpec::KeepRuns::kAll;
  } else if (o.runs == "none") {
    spec.runs = MonteCarloSpec::KeepRuns::kNone;
  } else {
    throw UsageError("--runs: '" + o.runs + "' is not first, all or none");
  }
  try {
    validateMonteCarloSpec(phantom, spec);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (o.plots && !ctx.hooks.campaign_plots) throw UsageError("--plots: this build has no chart renderer");
  const std::unique_ptr<StagedDirectory> staged = stagedOutput(o.out, file);
  Progress progress(ctx.err, o.quiet, "campaign");
  const MonteCarloResult result = runMonteCarlo(phantom, spec, std::ref(progress));
  progress.end();
  // Everything into the staged directory, then in place of the old outputs at once.
  const std::filesystem::path dir = staged->path();
  writeMonteCarlo(result, spec, phantom, file, dir);
  if (o.plots) {
    std::string error;
    if (!ctx.hooks.campaign_plots(result, spec, dir.string(), &error)) {
      ctx.err << "needlelab: plots: " << error << "; " << o.out << " was left as it was\n";
      return kExitUsage;
    }
  }
  staged->commit();
  if (o.plots) ctx.out << "plots written to " << o.out << "/plots\n";
  if (spec.shard_count == 1) ctx.out << sampleSummaryMarkdown(summarizeSamples(result), spec) << '\n';
  ctx.out << "campaign: " << result.rows.size() << " sample runs"
          << (spec.shard_count > 1 ? " (shard " + o.shard + ")" : std::string()) << " in "
          << std::fixed << std::setprecision(2) << progress.seconds() << " s; written to " << o.out
          << " (manifest.json, samples.csv" << (spec.shard_count == 1 ? ", summary.csv, summary.md" : "")
          << ", runs/)\n";
  return kExitOk;
}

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
  // The law's options, each checked here so that the error names the option.
  for (const auto& [option, key, text] : o.law) {
    ControllerSettings probe;
    std::string why;
    if (!setControllerField(probe, key, text, why)) throw UsageError(option + ": " + why);
    // Range and name errors here; "needs a mechanics-based controller" per controller below.
    if (const std::optional<SettingsProblem> p = checkControllerSettings(probe);
        p && p->key == key && p->what.find("needs a mechanics-based") == std::string::npos) {
      throw UsageError(option + ": " + p->what);
    }
    spec.settings.emplace_back(key, text);
  }
  for (const std::string& kv : o.set) {
    const auto [key, text] = settingOption("--set", kv);
    ControllerSettings probe;
    std::string why;
    if (!setControllerField(probe, key, text, why)) throw UsageError("--set " + key + ": " + why);
    spec.settings.emplace_back(key, text);
  }
  if (!o.jobs.empty()) spec.jobs = integerOption("--jobs", o.jobs, 1);
  Phantom phantom = loadPhantom(file);
  warnAboutPhantom(phantom, file, ctx.err);
  applyEntryOption(o.entry, phantom);
  try {
    validateStudySpec(phantom, spec);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    // A setting refused for one controller: name the option that set it.
    for (const LawOption& lo : kLawOptions) {
      if (what.find(std::string(": ") + lo.key + ": ") != std::string::npos) {
        what = std::string(lo.option) + ": " + what;
        break;
      }
    }
    throw UsageError(what);
  }
  if (!o.samples.empty()) return runCampaign(o, spec, phantom, file, ctx);
  if (!o.campaign_options_given.empty()) {
    throw UsageError(o.campaign_options_given.front() + " needs --samples (a Monte-Carlo study)");
  }
  const std::unique_ptr<StagedDirectory> staged = stagedOutput(o.out, file);
  Progress progress(err, o.quiet, "study");
  const std::vector<RunResult> results = runStudy(phantom, spec, std::ref(progress));
  progress.end();
  const double study_secs = progress.seconds();
  // Everything into the staged directory, then in place of the old outputs at once.
  const std::filesystem::path dir = staged->path();
  writeStudy(results, dir);
  if (o.plots) {
    std::string plot_error;
    if (!ctx.hooks.study_plots(results, dir.string(), &plot_error)) {
      err << "needlelab: plots: " << plot_error << "; " << o.out << " was left as it was\n";
      return kExitUsage;
    }
  }
  staged->commit();
  if (o.plots) out << "plots written to " << o.out << "/plots\n";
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
      "study", "The study of the biopsy targets (the paper's twelve cores): every target × task × controller, run headless on all "
               "processor cores.");
  auto o = std::make_shared<StudyOptions>();
  addPhantomOption(*sub, o->phantom);
  addEntryOption(*sub, o->entry);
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
                  "comma-separated controllers: " + controllerKindsHelp())
      ->type_name("LIST")
      ->default_str("data,data-raw,mech+50,mech-50");
  sub->add_option("--jobs", o->jobs, "worker threads; results do not depend on it")
      ->type_name("N")
      ->default_str("the number of cores");
  sub->add_flag("--quiet", o->quiet, "no progress lines");
  // The law's options (issue: fewer or more inputs than outputs, constraints).
  std::vector<std::pair<CLI::Option*, const LawOption*>> law;
  auto law_values = std::make_shared<std::vector<std::string>>(std::size(kLawOptions));
  for (std::size_t i = 0; i < std::size(kLawOptions); ++i) {
    const LawOption& lo = kLawOptions[i];
    law.emplace_back(sub->add_option(lo.option, (*law_values)[i], lo.help)->type_name(lo.type), &lo);
  }
  sub->add_option("--set", o->set,
                  "any controller setting for every controller, KEY=VALUE (repeatable; keys as in "
                  "the session file's controller object, e.g. nullspace_gain=0.3)")
      ->type_name("KEY=VALUE");
  // The Monte-Carlo study.
  sub->add_option("--samples", o->samples,
                                  "a Monte-Carlo study: every target × task × controller on N samples of "
                                  "the tissue and the sensor noise (writes manifest.json, samples.csv, "
                                  "summary.csv, summary.md, runs/)")
                      ->type_name("N");
  std::vector<CLI::Option*> campaign = {
      sub->add_option("--seed", o->seed, "campaign seed S; sample k's streams come from (S, k)")
          ->type_name("S")
          ->default_str("1"),
      sub->add_option("--vary", o->vary,
                      "tissue variation, comma-separated, or none: " + variationHelp())
          ->type_name("SPEC")
          ->default_str("none"),
      sub->add_option("--sensor", o->sensor,
                      "how the tip is measured: " + sensorHelp())
          ->type_name("SPEC")
          ->default_str("ideal"),
      sub->add_option("--filter", o->filter, "the tip estimate: " + choiceHelp(tipFilterChoices()))->type_name("F")->default_str("none"),
      sub->add_option("--lesion-radius", o->lesion_radius,
                      "a hit: the biopsy core passes within this of the target")
          ->type_name("MM")
          ->default_str("5"),
      sub->add_option("--core-length", o->core_length, "length of the biopsy core, centred on the final tip")
          ->type_name("MM")
          ->default_str("20"),
      sub->add_option("--shard", o->shard,
                      "run the samples k with k mod N = K into a shard directory; combine with merge")
          ->type_name("K/N")
          ->default_str("0/1"),
      sub->add_option("--runs", o->runs, "step files of the first sample, all samples or none")
          ->type_name("first|all|none")
          ->default_str("first")};
  sub->add_flag("--plots", o->plots,
                "also render each run's tip, input and error charts (offscreen) to "
                "DIR/plots/<target>_<task>_<controller>_{tip,inputs,error}.{png,svg}; with "
                "--samples, box plots of pass distance and P per controller and a histogram of "
                "pass distance per target");
  sub->callback([o, targets, tasks, controllers, campaign, law, law_values, &ctx] {
    o->law.clear();
    for (std::size_t i = 0; i < law.size(); ++i) {
      if (law[i].first->count() > 0) {
        o->law.emplace_back(law[i].second->option, law[i].second->key, (*law_values)[i]);
      }
    }
    o->targets_given = targets->count() > 0;
    o->tasks_given = tasks->count() > 0;
    o->controllers_given = controllers->count() > 0;
    o->campaign_options_given.clear();
    for (CLI::Option* opt : campaign) {
      if (opt->count() > 0) o->campaign_options_given.push_back(opt->get_name());
    }
    ctx.status = runStudyCommand(*o, ctx);
  });
}

}  // namespace needlelab::cli
