#include <filesystem>
#include <set>
#include <sstream>

#include "command.h"
#include "io/numbers.h"
#include "phantom/scene_diff.h"

#ifndef NEEDLELAB_SOURCE_DATA_DIR
#define NEEDLELAB_SOURCE_DATA_DIR "."
#endif
#ifndef NEEDLELAB_DATA_DIR_FROM_BIN
#define NEEDLELAB_DATA_DIR_FROM_BIN "../share/needlelab"
#endif

namespace needlelab::cli {

void defineInsert(CLI::App& app, CommandContext& ctx);
void defineSolve(CLI::App& app, CommandContext& ctx);
void defineStudy(CLI::App& app, CommandContext& ctx);
void defineCalibrate(CLI::App& app, CommandContext& ctx);
void defineScreenshot(CLI::App& app, CommandContext& ctx);
void defineMerge(CLI::App& app, CommandContext& ctx);
void defineSession(CLI::App& app, CommandContext& ctx);
void defineReport(CLI::App& app, CommandContext& ctx);
void defineServe(CLI::App& app, CommandContext& ctx);
void definePlot(CLI::App& app, CommandContext& ctx);

// The table: a new subcommand is a file in app/commands/ and a row here.
const CommandEntry kCommands[] = {
    {"insert", defineInsert},       {"solve", defineSolve},
    {"study", defineStudy},         {"merge", defineMerge},
    {"calibrate", defineCalibrate}, {"session", defineSession},
    {"screenshot", defineScreenshot}, {"report", defineReport},
    {"plot", definePlot},           {"serve", defineServe},
};
const std::size_t kCommandCount = sizeof kCommands / sizeof kCommands[0];

namespace {

namespace fs = std::filesystem;

/// The data directory's mark: the bundled prostate phantom.
bool holdsBundledData(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "phantoms" / "prostate.json", ec);
}

fs::path& dataDirectoryOverride() {
  static fs::path dir;
  return dir;
}

}  // namespace

bool setDataDirectory(const std::string& dir) {
  if (!holdsBundledData(dir)) return false;
  dataDirectoryOverride() = dir;
  return true;
}

std::string dataDirectory() {
  if (!dataDirectoryOverride().empty()) return dataDirectoryOverride().string();
  // An installed program: <prefix>/bin/needlelab beside <prefix>/share/needlelab.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = (exe.parent_path() / NEEDLELAB_DATA_DIR_FROM_BIN).lexically_normal();
    if (holdsBundledData(installed)) return installed.string();
  }
  return NEEDLELAB_SOURCE_DATA_DIR;
}

std::string defaultPhantom() { return (fs::path(dataDirectory()) / "phantoms" / "prostate.json").string(); }

double decimalOption(const std::string& option, const std::string& text) {
  const std::optional<double> v = parseDecimal(text);
  if (!v) throw UsageError(option + ": '" + text + "' is not a finite decimal number");
  return *v;
}

int integerOption(const std::string& option, const std::string& text, int min) {
  const std::optional<int> v = parseInteger(text);
  if (!v) throw UsageError(option + ": '" + text + "' is not a decimal integer");
  if (*v < min) throw UsageError(option + ": must be at least " + std::to_string(min));
  return *v;
}

std::vector<std::string> listOption(const std::string& option, const std::string& text) {
  if (text.empty()) throw UsageError(option + ": empty list");
  std::vector<std::string> items;
  std::set<std::string> seen;
  std::string item;
  std::istringstream in(text + ",");
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw UsageError(option + ": empty item in '" + text + "'");
    if (!seen.insert(item).second) throw UsageError(option + ": '" + item + "' is listed twice");
    items.push_back(item);
  }
  return items;
}

std::pair<std::string, std::string> settingOption(const std::string& option, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError(option + ": '" + text + "' is not KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void checkPathOptions(CLI::App& app) {
  // An empty path would read as "not given" and silently become the default (the bundled
  // phantom for --phantom): refused, naming the option.
  const CLI::Validator non_empty(
      [](const std::string& value) {
        return value.empty()
                   ? std::string("an empty path (give a file name, or leave the option out)")
                   : std::string();
      },
      "", "non-empty path");
  for (CLI::Option* opt : app.get_options()) {
    const std::string& type = opt->get_type_name();
    if (type.starts_with("FILE") || type.starts_with("DIR")) opt->check(non_empty);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) checkPathOptions(*sub);
}

void checkOutputFileOption(const std::string& option, const std::filesystem::path& out,
                           std::initializer_list<std::string_view> extensions,
                           const std::vector<NamedPath>& inputs) {
  try {
    checkOutputFileName(option, out, extensions);
    checkOutputSpareInputs(option, out, inputs);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

CLI::Option* addPhantomOption(CLI::App& app, std::string& file) {
  return app.add_option("--phantom", file, "phantom JSON file (phantoms/README.md)")
      ->type_name("FILE")
      ->default_str("the bundled prostate phantom");
}

CLI::Option* addEntryOption(CLI::App& app, std::string& entry) {
  return app
      .add_option("--entry", entry,
                  "free: enter at the offset that makes the straight insertion hit; hole: at the "
                  "centre of the template hole nearest to it (steering corrects the rest)")
      ->type_name("free|hole")
      ->default_str("the phantom's planning.entry (free if absent)");
}

void warnAboutPhantom(const Phantom& phantom, const std::filesystem::path& file, std::ostream& err) {
  for (const std::string& w : sceneWarnings(phantom.scene)) {
    err << "needlelab: warning: " << file.string() << ": " << w << "\n";
  }
}

void applyEntryOption(const std::string& text, Phantom& phantom) {
  if (text.empty()) return;
  const std::optional<EntryMode> mode = parseEntryMode(text);
  if (!mode) throw UsageError("--entry: unknown entry '" + text + "' (accepted: free, hole)");
  phantom.planning.entry = *mode;
}

}  // namespace needlelab::cli
