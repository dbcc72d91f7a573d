#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string_view>

namespace needlelab {

/// Writes `content` to `file` so that the file is either the old one or the complete new
/// one, never a truncated mix: a temporary file beside it is written, flushed to the disk
/// (fsync), given the old file's permissions and renamed over it; then the directory is
/// flushed. Throws std::runtime_error naming the file and the system's reason on failure;
/// the old file is then byte for byte as it was and no temporary is left.
void writeFileAtomically(const std::filesystem::path& file, std::string_view content);

/// Size limits of what NeedleLab reads: JSON documents (phantoms, sessions, manifests) and
/// CSV tables (measurements, samples, runs).
inline constexpr std::size_t kMaxDocumentBytes = std::size_t{16} << 20;
inline constexpr std::size_t kMaxCsvBytes = std::size_t{64} << 20;
/// A shard's samples.csv, read back by `merge`: NeedleLab's own output, up to the
/// kMaxRunsPerShard rows one process may make (~250 bytes each).
inline constexpr std::size_t kMaxSamplesCsvBytes = std::size_t{4} << 30;

/// Reads a whole regular file of at most `max_bytes`; throws std::runtime_error naming the
/// file and the reason (the system's, or: a directory, a FIFO, a device, too large) if it
/// cannot be read. Never blocks on a FIFO and never reads a device.
[[nodiscard]] std::string readFile(const std::filesystem::path& file,
                                   std::size_t max_bytes = kMaxDocumentBytes);

/// The steps of writeFileAtomically, for tests that make one of them fail.
enum class AtomicWriteStep { kCreate, kWrite, kSync, kRename };
/// Test seam: while set, called before each step; returning false makes the step fail as
/// if the system had refused it (EIO). Pass an empty function to remove it.
void setAtomicWriteFaultInjector(std::function<bool(AtomicWriteStep)> injector);

}  // namespace needlelab
