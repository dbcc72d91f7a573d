#pragma once

// The command-line reference (docs/CLI.md) from the command table: `needlelab --help-markdown`.

#include <string>

namespace CLI {
class App;
}

namespace needlelab::cli {

/// The command line's help as Markdown: a table of the commands, then the program's help and
/// each command's, exactly as `needlelab --help` and `needlelab COMMAND --help` print them.
/// `bash .ci/cli-reference` writes it to docs/CLI.md; a test fails when that file is stale.
[[nodiscard]] std::string helpMarkdown(CLI::App& app);

}  // namespace needlelab::cli
