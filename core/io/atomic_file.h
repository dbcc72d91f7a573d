#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace needlelab {

/// Writes `content` to `file` so that the file is either the old one or the complete new
/// one, never a truncated mix: a temporary file beside it is written, flushed to the disk
/// (fsync), given the old file's permissions and renamed over it; then the directory is
/// flushed. Throws std::runtime_error naming the file and the system's reason on failure;
/// the old file is then byte for byte as it was and no temporary is left.
void writeFileAtomically(const std::filesystem::path& file, std::string_view content);

/// One file of a set written together.
struct FileContent {
  std::filesystem::path file;
  std::string_view content;
};
/// Writes several files as one (a report's PDF and its CSV): every file's temporary is
/// written and flushed first, and only when all are complete are they renamed into place, so
/// that a full disk or a refused path leaves every old file as it was and the set never out
/// of step. Throws std::runtime_error as writeFileAtomically.
void writeFilesAtomically(std::span<const FileContent> files);

/// An output directory written as a whole (a study, a campaign, a merge, a calibration
/// report): the files go into a temporary sibling, and commit() puts it in the place of the
/// old directory in one step (Linux's renameat2 with RENAME_EXCHANGE; the old one is then
/// removed), so that a reader sees either the old outputs or the complete new ones, never a
/// mix of two studies and never a summary listing runs that are not there. An interrupt or a
/// failure before commit() leaves the old directory whole (the destructor removes the
/// temporary; after a kill it stays as `<dir>.tmp-N`, beside it).
///
/// The directory must be missing (its missing parents are made, as `mkdir -p` would: a
/// cluster's `shards/K`), empty, or hold only what NeedleLab writes there
/// (kOutputDirectoryNames): anything else is refused before any work, so that `--out .` or
/// `--out ~` never replaces someone's files.
class StagedDirectory {
 public:
  /// Checks `dir` (throws std::runtime_error naming it and why it cannot be replaced).
  explicit StagedDirectory(std::filesystem::path dir);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The temporary directory to write into (created on the first call).
  [[nodiscard]] const std::filesystem::path& path();
  /// Puts the temporary in place of the directory. Throws std::runtime_error on failure,
  /// the old directory then being as it was.
  void commit();

 private:
  std::filesystem::path dir_, tmp_;
  bool committed_ = false;
};
/// What NeedleLab writes in an output directory; StagedDirectory replaces only a directory
/// holding nothing else.
inline constexpr std::string_view kOutputDirectoryNames[] = {
    "summary.csv", "summary.md",      "manifest.json",    "samples.csv",     "runs",
    "plots",       "calibration.txt", "calibration.json", "calibration.png", "calibration.svg"};

/// A file or directory the command reads (an option's name and its path).
struct NamedPath {
  std::string option;
  std::filesystem::path path;
};
/// Refuses an output that would destroy an input: the same file after resolving links (or
/// a hard link to it), an input inside an output directory, or an output inside an input
/// directory. Throws std::invalid_argument "OPTION: 'out' is the input of --phantom ('in')".
void checkOutputSpareInputs(const std::string& option, const std::filesystem::path& out,
                            const std::vector<NamedPath>& inputs);
/// Refuses an output file whose name does not end in one of `extensions` (".pdf"), and one
/// whose directory does not exist. Throws std::invalid_argument "OPTION: why".
void checkOutputFileName(const std::string& option, const std::filesystem::path& out,
                         std::initializer_list<std::string_view> extensions);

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

/// readFile, its failure thrown as the reader's own error (PhantomError, SessionError, ...)
/// with the same message.
template <class Error>
[[nodiscard]] std::string readFileOr(const std::filesystem::path& file,
                                     std::size_t max_bytes = kMaxDocumentBytes) {
  try {
    return readFile(file, max_bytes);
  } catch (const std::runtime_error& e) {
    throw Error(e.what());
  }
}

/// The steps of writeFileAtomically, for tests that make one of them fail.
enum class AtomicWriteStep { kCreate, kWrite, kSync, kRename };
/// Test seam: while set, called before each step; returning false makes the step fail as
/// if the system had refused it (EIO). Pass an empty function to remove it.
void setAtomicWriteFaultInjector(std::function<bool(AtomicWriteStep)> injector);

}  // namespace needlelab
