#include <set>
#include <sstream>

#include "command.h"
#include "io/numbers.h"

#ifndef NEEDLELAB_DEFAULT_PHANTOM
#define NEEDLELAB_DEFAULT_PHANTOM "phantoms/prostate.json"
#endif

namespace needlelab::cli {

void defineInsert(CLI::App& app, CommandContext& ctx);
void defineSolve(CLI::App& app, CommandContext& ctx);
void defineStudy(CLI::App& app, CommandContext& ctx);
void defineCalibrate(CLI::App& app, CommandContext& ctx);
void defineScreenshot(CLI::App& app, CommandContext& ctx);
void defineMerge(CLI::App& app, CommandContext& ctx);
void defineSession(CLI::App& app, CommandContext& ctx);

// The table: a new subcommand is a file in app/commands/ and a row here.
const CommandEntry kCommands[] = {
    {"insert", defineInsert},       {"solve", defineSolve},
    {"study", defineStudy},         {"merge", defineMerge},
    {"calibrate", defineCalibrate}, {"session", defineSession},
    {"screenshot", defineScreenshot},
};
const std::size_t kCommandCount = sizeof kCommands / sizeof kCommands[0];

std::string defaultPhantom() { return NEEDLELAB_DEFAULT_PHANTOM; }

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

CLI::Option* addPhantomOption(CLI::App& app, std::string& file) {
  return app.add_option("--phantom", file, "phantom JSON file (phantoms/README.md)")
      ->type_name("FILE")
      ->default_str("the bundled prostate phantom");
}

}  // namespace needlelab::cli
