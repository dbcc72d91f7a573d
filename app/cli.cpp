#include "cli.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <ostream>

#include "command.h"
#include "help_markdown.h"
#include "io/measurements_csv.h"
#include "io/monte_carlo_files.h"
#include "io/phantom_file.h"
#include "io/session_file.h"

#ifndef NEEDLELAB_VERSION
#define NEEDLELAB_VERSION "unknown"
#endif

namespace needlelab::cli {

namespace {

constexpr const char* kFooter =
    "Exit status: 0 success, 2 bad arguments or input file, 3 the solver or a run did not "
    "converge.\nPer-command options: needlelab COMMAND --help.";

/// Thrown by --help-markdown as CLI11 throws CallForHelp, once the command table is defined.
struct CallForMarkdownHelp {};

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        const GuiHooks& hooks) {
  CommandContext ctx{out, err, hooks};
  CLI::App app("NeedleLab: simulate and steer bevel-tip needles through layered tissue.\n"
               "Without a command: the desktop application (offscreen when there is no "
               "display).",
               "needlelab");
  app.footer(kFooter);
  app.set_version_flag("--version", std::string("needlelab ") + NEEDLELAB_VERSION);
  app.set_help_all_flag("--help-all", "Print the help of every command and exit");
  app.add_flag_callback("--help-markdown", [] { throw CallForMarkdownHelp{}; },
                        "Print the help of every command as Markdown (docs/CLI.md) and exit")
      ->trigger_on_parse();
  std::string phantom, session;
  auto* phantom_opt = addPhantomOption(app, phantom);
  auto* session_opt =
      app.add_option("--session", session, "session file to open in the window")->type_name("FILE");
  phantom_opt->excludes(session_opt);
  std::string lang;
  app.add_option("--lang", lang,
                 "the window's language (de, en, …; default: $NEEDLELAB_LANG, else the system's locale)")
      ->type_name("LANG");
  for (std::size_t i = 0; i < kCommandCount; ++i) kCommands[i].define(app, ctx);
  checkPathOptions(app);
  app.require_subcommand(0, 1);
  app.callback([&] {
    if (!app.get_subcommands().empty()) return;
    // The window.
    if (!hooks.window) throw UsageError("this build has no window; give a command");
    // The window reads its language from the environment (ui/gui_main.h installTranslations).
    if (!lang.empty()) ::setenv("NEEDLELAB_LANG", lang.c_str(), 1);
    ctx.status = hooks.window(session.empty() && phantom.empty() ? defaultPhantom() : phantom, session);
  });

  // "Try 'needlelab study --help'" after an error in a command.
  auto hint = [&app] {
    const auto subs = app.get_subcommands();
    return "Try 'needlelab " + (subs.empty() ? std::string() : subs.front()->get_name() + " ") +
           "--help'.\n";
  };
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 reads it backwards
    app.parse(reversed);
    return ctx.status;
  } catch (const CLI::CallForHelp&) {
    out << (app.get_subcommands().empty() ? app.help() : app.get_subcommands().front()->help());
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CallForMarkdownHelp&) {
    out << helpMarkdown(app);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << '\n';
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    err << "needlelab: " << e.what() << '\n' << hint();
  } catch (const UsageError& e) {
    err << "needlelab: " << e.what() << '\n' << hint();
  } catch (const MeasurementError& e) {
    err << "needlelab: invalid measurements: " << e.what() << '\n';
  } catch (const PhantomError& e) {
    err << "needlelab: invalid phantom: " << e.what() << '\n';
  } catch (const SessionError& e) {
    err << "needlelab: invalid session: " << e.what() << '\n';
  } catch (const CampaignError& e) {
    err << "needlelab: " << e.what() << '\n';
  } catch (const std::exception& e) {
    err << "needlelab: " << e.what() << '\n';
  }
  return kExitUsage;
}

}  // namespace needlelab::cli
