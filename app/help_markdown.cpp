#include "help_markdown.h"

#include <CLI/CLI.hpp>
#include <sstream>

namespace needlelab::cli {

namespace {

/// The first line of a description, safe in a Markdown table cell.
std::string tableCell(const std::string& text) {
  std::string cell = text.substr(0, text.find('\n'));
  std::string escaped;
  for (const char c : cell) {
    if (c == '|') escaped += '\\';
    escaped += c;
  }
  return escaped;
}

void helpBlock(std::ostringstream& s, const std::string& help) {
  s << "```text\n" << help;
  if (!help.empty() && help.back() != '\n') s << '\n';
  s << "```\n";
}

}  // namespace

std::string helpMarkdown(CLI::App& app) {
  const std::vector<CLI::App*> commands = app.get_subcommands([](CLI::App*) { return true; });
  std::ostringstream s;
  s << "# Command-line reference\n\n"
    << "<!-- Generated from the command table (app/commands.cpp) by `needlelab --help-markdown`;\n"
    << "     do not edit: run `bash .ci/cli-reference`. A test fails when this file is stale. -->\n\n"
    << "Every command and option of `" << app.get_name() << "`, as `" << app.get_name()
    << " --help` and `" << app.get_name() << " COMMAND --help` print them. What the commands are "
    << "for, with examples: [USER_GUIDE.md](USER_GUIDE.md).\n\n"
    << "| Command | What it does |\n|---|---|\n";
  for (const CLI::App* c : commands) {
    s << "| [`" << c->get_name() << "`](#" << app.get_name() << '-' << c->get_name() << ") | "
      << tableCell(c->get_description()) << " |\n";
  }
  s << "\n## " << app.get_name() << "\n\n";
  helpBlock(s, app.help());
  for (CLI::App* c : commands) {
    s << "\n## " << app.get_name() << ' ' << c->get_name() << "\n\n";
    helpBlock(s, c->help());
  }
  return s.str();
}

}  // namespace needlelab::cli
