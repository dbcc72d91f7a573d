#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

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

/// The longest notes text `session --notes` reads, in bytes: even written with every byte
/// escaped (6 bytes per control character), the notes leave room within kMaxDocumentBytes
/// for the phantom and the runs, so that the session NeedleLab writes also opens.
inline constexpr std::size_t kMaxNotesBytes = std::size_t{1} << 20;

/// Reads a session's notes from a text file with the documents' strict reader (a regular
/// file only, never a FIFO or a device; at most kMaxNotesBytes; UTF-8), trailing blank lines
/// and spaces dropped. Throws SessionError naming the file and the reason.
[[nodiscard]] std::string loadNotes(const std::filesystem::path& file);

/// The session as JSON text: every field of every struct, steps with named fields.
/// A background image's file is written relative to `relative_to` (the file's directory).
[[nodiscard]] std::string sessionToJson(const Session& session, const std::filesystem::path& relative_to = {});
/// Throws SessionError (the phantom part's errors are reported as "phantom.<field>"). A
/// malformed results table ("study", "campaign") with `problems` given is left out, the
/// rest read, and said there (naming the file and the field); without, it throws too.
[[nodiscard]] Session parseSession(const std::string& text, const std::string& source,
                                   std::vector<std::string>* problems = nullptr);
[[nodiscard]] Session loadSession(const std::filesystem::path& file, std::vector<std::string>* problems = nullptr);
/// Atomic: a failed save leaves the previous file as it was. A session that could not be
/// opened again (text that is not UTF-8, a document beyond kMaxDocumentBytes) is refused with
/// SessionError naming the file, and nothing is written.
void saveSession(const Session& session, const std::filesystem::path& file);

}  // namespace needlelab
