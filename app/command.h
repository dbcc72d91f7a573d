#pragma once

// The command table: each subcommand lives in app/commands/<name>.cpp and is listed once in
// app/commands.cpp; CLI11 builds --help and per-command help from it.

#include <CLI/App.hpp>
#include <functional>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>

#include "cli.h"
#include "io/atomic_file.h"
#include "phantom/phantom.h"

namespace needlelab::cli {

/// A usage error: wrong or missing option value (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What every command runs with: the streams, the GUI hooks and where to put its status.
struct CommandContext {
  std::ostream& out;
  std::ostream& err;
  const GuiHooks& hooks;
  int status = kExitOk;
};

/// Defines one subcommand on `app`: its options and the callback that runs it (and sets
/// ctx.status).
using DefineCommand = void (*)(CLI::App& app, CommandContext& ctx);

struct CommandEntry {
  const char* name;
  DefineCommand define;
};

/// Every subcommand, in the order --help lists them.
extern const CommandEntry kCommands[];
extern const std::size_t kCommandCount;

/// A whole decimal number for an option: throws UsageError "--depth: 'abc' is not a finite
/// decimal number".
[[nodiscard]] double decimalOption(const std::string& option, const std::string& text);
/// A whole decimal integer for an option, at least `min`.
[[nodiscard]] int integerOption(const std::string& option, const std::string& text, int min);
/// "a,b,c" into its items; an empty item (",," or a trailing comma) or a repeated one is
/// refused naming the option.
[[nodiscard]] std::vector<std::string> listOption(const std::string& option,
                                                  const std::string& text);

/// "KEY=VALUE" of --set into its parts: throws UsageError "OPTION: 'x' is not KEY=VALUE".
[[nodiscard]] std::pair<std::string, std::string> settingOption(const std::string& option,
                                                                const std::string& text);

/// Gives every option of `app` and its subcommands whose value is a path (type name FILE…
/// or DIR…) a check that refuses an empty value: "--phantom: an empty path (…)".
void checkPathOptions(CLI::App& app);

/// Adds the --phantom option every simulation command has.
CLI::Option* addPhantomOption(CLI::App& app, std::string& file);

/// An output file of an option, checked before any work: one of `extensions`, in a directory
/// that exists, and none of `inputs` (checkOutputFileName, checkOutputSpareInputs); throws
/// UsageError naming the option.
void checkOutputFileOption(const std::string& option, const std::filesystem::path& out,
                           std::initializer_list<std::string_view> extensions,
                           const std::vector<NamedPath>& inputs);

/// Adds --entry free|hole: the plans' entry, overriding the phantom's planning.entry.
CLI::Option* addEntryOption(CLI::App& app, std::string& entry);
/// Sets the phantom's planning.entry from --entry's text (empty: the file's choice stays);
/// throws UsageError naming --entry for another word.
void applyEntryOption(const std::string& text, Phantom& phantom);

/// Says on `err` what the phantom read from `file` accepts but makes no physical sense
/// (sceneWarnings: "needlelab: warning: FILE: prostate: μ = 0 Pa, …"); the command goes on.
void warnAboutPhantom(const Phantom& phantom, const std::filesystem::path& file, std::ostream& err);

}  // namespace needlelab::cli
