#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "session/session.h"

namespace needlelab {

/// The session format version this NeedleLab writes; it reads this and every older one.
/// Version 1 kept 10 controller settings and steps as 16 positional numbers.
inline constexpr int kSessionFormatVersion = 2;

/// A damaged session file; what() names the file and the field.
class SessionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The session as JSON text: every field of every struct, steps with named fields.
/// A background image's file is written relative to `relative_to` (the file's directory).
[[nodiscard]] std::string sessionToJson(const Session& session, const std::filesystem::path& relative_to = {});
/// Throws SessionError (the phantom part's errors are reported as "phantom.<field>").
[[nodiscard]] Session parseSession(const std::string& text, const std::string& source);
[[nodiscard]] Session loadSession(const std::filesystem::path& file);
/// Atomic: a failed save leaves the previous file as it was.
void saveSession(const Session& session, const std::filesystem::path& file);

}  // namespace needlelab
