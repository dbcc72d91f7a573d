#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>

#include "phantom/phantom.h"

namespace needlelab {

/// The phantom file format version this NeedleLab writes; it reads this and every older one
/// (a file without "version" is version 1).
inline constexpr int kPhantomFormatVersion = 2;

/// A phantom file that cannot be used; what() names the file, the field and the problem.
class PhantomError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates a phantom file (format: phantoms/README.md). Throws PhantomError.
[[nodiscard]] Phantom loadPhantom(const std::filesystem::path& file);

/// Parses phantom JSON text; `source` names it in error messages. Throws PhantomError.
[[nodiscard]] Phantom parsePhantom(const std::string& text, const std::string& source);

/// Reads a phantom from a parsed JSON object; error paths get `prefix` (e.g. "phantom.").
[[nodiscard]] Phantom phantomFromJson(const nlohmann::json& doc, const std::string& source,
                                      const std::string& prefix);
/// The phantom as a JSON object (what phantomToJson prints): every field of every struct.
/// A background image's file is written relative to `relative_to` (the file's directory).
[[nodiscard]] nlohmann::json phantomJson(const Phantom& phantom, const std::filesystem::path& relative_to = {});

/// Serialises a phantom to JSON text that parsePhantom reads back equal.
[[nodiscard]] std::string phantomToJson(const Phantom& phantom, const std::filesystem::path& relative_to = {});

/// Writes a phantom file atomically (temporary file, then rename).
void savePhantom(const Phantom& phantom, const std::filesystem::path& file);

}  // namespace needlelab
