#pragma once

#include <filesystem>
#include <string_view>

namespace needlelab {

/// Writes `content` to `file` so that the file is either the old one or the complete new
/// one, never a truncated mix: write a temporary file beside it, flush, then rename over.
/// Throws std::runtime_error naming the file on failure (the old file is then untouched).
void writeFileAtomically(const std::filesystem::path& file, std::string_view content);

/// Reads a whole file; throws std::runtime_error naming the file if it cannot be read.
[[nodiscard]] std::string readFile(const std::filesystem::path& file);

}  // namespace needlelab
