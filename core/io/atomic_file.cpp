#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace needlelab {

namespace {

std::function<bool(AtomicWriteStep)>& injector() {
  static std::function<bool(AtomicWriteStep)> f;
  return f;
}

/// False (errno EIO) if a test made this step fail.
bool allowed(AtomicWriteStep step) {
  if (injector() && !injector()(step)) {
    errno = EIO;
    return false;
  }
  return true;
}

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what, int err) {
  throw std::runtime_error(file.string() + ": " + what + ": " + std::strerror(err) +
                           "; the file was left as it was");
}

}  // namespace

void setAtomicWriteFaultInjector(std::function<bool(AtomicWriteStep)> f) {
  injector() = std::move(f);
}

namespace {

/// Writes `content` to a new temporary file beside `file`, with the old file's permissions,
/// flushed to the disk and closed; returns its name. Throws (no temporary left) on failure.
std::string stageFile(const std::filesystem::path& file, std::string_view content) {
  // A unique temporary name in the same directory, so that rename() stays on one filesystem.
  std::random_device rd;
  const std::string tmp = file.string() + ".tmp-" + std::to_string(rd());
  // Keep the permissions of the file being replaced.
  mode_t mode = 0644;
  struct stat old {};
  if (::stat(file.c_str(), &old) == 0) mode = old.st_mode & 07777;

  const int fd = allowed(AtomicWriteStep::kCreate)
                     ? ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode)
                     : -1;
  if (fd < 0) fail(file, "cannot create a temporary file beside it", errno);
  auto abandon = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(file, what, err);
  };
  // Write everything, then flush it to the disk.
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = allowed(AtomicWriteStep::kWrite)
                          ? ::write(fd, content.data() + done, content.size() - done)
                          : -1;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) abandon("write failed (disk full?)");
    done += static_cast<std::size_t>(n);
  }
  if (content.empty() && !allowed(AtomicWriteStep::kWrite)) abandon("write failed (disk full?)");
  if (::fchmod(fd, mode) != 0) abandon("cannot set the file's permissions");
  if (!allowed(AtomicWriteStep::kSync) || ::fsync(fd) != 0) abandon("cannot flush to the disk");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "cannot close the temporary file", err);
  }
  return tmp;
}

/// Flushes a directory's entries (a rename in it) to the disk; best effort.
void syncDirectory(const std::filesystem::path& dir) {
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

/// Renames a staged temporary over its file; throws (temporary removed) on failure.
void replaceWith(const std::filesystem::path& file, const std::string& tmp) {
  if (!allowed(AtomicWriteStep::kRename) || ::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "cannot replace the file", err);
  }
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& file, std::string_view content) {
  const std::string tmp = stageFile(file, content);
  // Replace, then flush the directory so that the rename itself survives a power cut.
  replaceWith(file, tmp);
  syncDirectory(file.parent_path());
}

void writeFilesAtomically(std::span<const FileContent> files) {
  // A directory where a file should go is the one refusal a rename could still meet once the
  // temporaries beside it were made (their directory is writable): checked first.
  for (const FileContent& f : files) {
    struct stat st {};
    if (::stat(f.file.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      fail(f.file, "cannot replace it", EISDIR);
  }
  // Every temporary complete before any file is replaced.
  std::vector<std::string> staged;
  try {
    for (const FileContent& f : files) staged.push_back(stageFile(f.file, f.content));
  } catch (...) {
    for (const std::string& tmp : staged) ::unlink(tmp.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    try {
      replaceWith(files[i].file, staged[i]);
    } catch (...) {
      for (std::size_t k = i + 1; k < staged.size(); ++k) ::unlink(staged[k].c_str());
      throw;
    }
  }
  for (const FileContent& f : files) syncDirectory(f.file.parent_path());
}

namespace {

namespace fs = std::filesystem;

/// The directory a path names, without a trailing separator ("out/" is "out").
fs::path directoryName(const fs::path& dir) {
  fs::path d = dir.lexically_normal();
  if (d.filename().empty() && d.has_parent_path()) d = d.parent_path();
  return d;
}

bool isOutputName(const std::string& name) {
  for (std::string_view n : kOutputDirectoryNames) {
    if (name == n) return true;
  }
  return false;
}

}  // namespace

StagedDirectory::StagedDirectory(fs::path dir) : dir_(directoryName(dir)) {
  const std::string name = dir_.string();
  if (name.empty() || dir_ == "." || dir_ == ".." || dir_ == "/") {
    // (Appended, not "'" + …: GCC 12 at -O3 warns falsely of an overlapping copy there.)
    std::string what = dir.empty() ? std::string("an empty name") : dir.string();
    what.append(": give a directory of its own for the outputs");
    throw std::runtime_error(what);
  }
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir_, ec);
  if (fs::exists(st)) {
    if (fs::is_symlink(st)) {
      throw std::runtime_error(name + ": a symbolic link; give the output directory itself");
    }
    if (!fs::is_directory(st)) throw std::runtime_error(name + ": exists and is not a directory");
    for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
      const std::string entry = e.path().filename().string();
      if (!isOutputName(entry)) {
        throw std::runtime_error(name + ": holds '" + entry +
                                 "', which NeedleLab did not write; give an empty directory, a new "
                                 "one, or one that holds only NeedleLab's outputs");
      }
    }
    if (ec) throw std::runtime_error(name + ": cannot be read: " + ec.message());
  }
  // Missing parents are made when the outputs are written (a cluster's shards/K); the
  // nearest one that exists must be a directory this process can write in.
  fs::path parent = dir_.has_parent_path() ? dir_.parent_path() : fs::path(".");
  while (!fs::exists(parent, ec)) {
    if (!parent.has_parent_path() || parent == parent.parent_path()) {
      parent = parent.is_absolute() ? parent.root_path() : fs::path(".");
      break;
    }
    parent = parent.parent_path();
  }
  if (!fs::is_directory(parent, ec)) {
    throw std::runtime_error(name + ": " + parent.string() + " is not a directory");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    const int err = errno;
    throw std::runtime_error(name + ": cannot write in " + parent.string() + ": " + std::strerror(err));
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_ && !tmp_.empty()) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

const fs::path& StagedDirectory::path() {
  if (tmp_.empty()) {
    if (dir_.has_parent_path()) {
      std::error_code ec;
      fs::create_directories(dir_.parent_path(), ec);
      if (ec) throw std::runtime_error(dir_.string() + ": cannot create " + dir_.parent_path().string() + ": " + ec.message());
    }
    std::random_device rd;
    fs::path tmp = dir_.string() + ".tmp-" + std::to_string(rd());
    if (::mkdir(tmp.c_str(), 0755) != 0) {
      const int err = errno;
      throw std::runtime_error(dir_.string() + ": cannot create the temporary directory " +
                               tmp.string() + " beside it: " + std::strerror(err));
    }
    tmp_ = std::move(tmp);
  }
  return tmp_;
}

void StagedDirectory::commit() {
  (void)path();  // an empty output is still a directory
  syncDirectory(tmp_);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(dir_, ec))) {
    // Exchange the two in one step, then remove the old outputs (now at the temporary's name).
    if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
      const int err = errno;
      if (err != EINVAL && err != ENOSYS && err != EXDEV) {
        throw std::runtime_error(dir_.string() + ": cannot replace it: " + std::strerror(err) +
                                 "; the old outputs were left as they were");
      }
      // A filesystem without the exchange: the old one aside, the new one in, the old one out.
      const fs::path old = tmp_.string() + ".old";
      fs::rename(dir_, old, ec);
      if (ec) throw std::runtime_error(dir_.string() + ": cannot replace it: " + ec.message());
      fs::rename(tmp_, dir_, ec);
      if (ec) {
        fs::rename(old, dir_);
        throw std::runtime_error(dir_.string() + ": cannot replace it: " + ec.message());
      }
      committed_ = true;
      fs::remove_all(old, ec);
    } else {
      committed_ = true;
      fs::remove_all(tmp_, ec);
    }
  } else {
    if (::rename(tmp_.c_str(), dir_.c_str()) != 0) {
      const int err = errno;
      throw std::runtime_error(dir_.string() +
                               ": cannot put the outputs in place: " + std::strerror(err));
    }
    committed_ = true;
  }
  syncDirectory(dir_.has_parent_path() ? dir_.parent_path() : fs::path("."));
}

namespace {

/// The path with links resolved as far as it exists.
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

/// `inner` lies inside `outer` (both resolved), or is it.
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

void checkOutputSpareInputs(const std::string& option, const fs::path& out,
                            const std::vector<NamedPath>& inputs) {
  const fs::path out_r = resolved(out);
  for (const NamedPath& in : inputs) {
    if (in.path.empty()) continue;
    std::error_code ec;
    const fs::path in_r = resolved(in.path);
    const bool same =
        (fs::exists(out, ec) && fs::exists(in.path, ec) && fs::equivalent(out, in.path, ec)) ||
        out_r == in_r;
    std::string how;
    if (same) {
      how = "is the input of " + in.option;
    } else if (fs::is_directory(out, ec) && within(in_r, out_r)) {
      how = "holds the input of " + in.option;
    } else if (fs::is_directory(in.path, ec) && within(out_r, in_r)) {
      how = "lies inside the input of " + in.option;
    }
    if (!how.empty()) {
      throw std::invalid_argument(option + ": '" + out.string() + "' " + how + " ('" +
                                  in.path.string() +
                                  "'); writing it would destroy that input: choose another output");
    }
  }
}

void checkOutputFileName(const std::string& option, const fs::path& out,
                         std::initializer_list<std::string_view> extensions) {
  std::string ext = out.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  bool known = false;
  std::string list;
  for (std::string_view e : extensions) {
    known |= ext == e;
    list += (list.empty() ? "" : ", ") + std::string(e);
  }
  if (!known) {
    throw std::invalid_argument(option + ": '" + out.string() + "' is not a " + list + " file");
  }
  std::error_code ec;
  if (fs::is_directory(out, ec))
    throw std::invalid_argument(option + ": '" + out.string() + "' is a directory");
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) {
    throw std::invalid_argument(option + ": '" + out.string() + "': the directory " +
                                parent.string() + " does not exist");
  }
}

std::string readFile(const std::filesystem::path& file, std::size_t max_bytes) {
  // Regular files only, checked before opening: a FIFO would block for ever, a device
  // (/dev/zero) would be read until memory runs out, a directory is not a document.
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    const int err = errno;
    throw std::runtime_error(file.string() + ": cannot open file: " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    const char* what = S_ISDIR(st.st_mode)                          ? "a directory"
                       : S_ISFIFO(st.st_mode)                       ? "a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                       : S_ISSOCK(st.st_mode)                       ? "a socket"
                                                                    : "not a regular file";
    throw std::runtime_error(file.string() + ": cannot read: " + what + ", not a regular file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    throw std::runtime_error(file.string() + ": " + std::to_string(st.st_size) +
                             " bytes, more than the limit of " + std::to_string(max_bytes >> 20) +
                             " MiB for this kind of file");
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    throw std::runtime_error(file.string() + ": cannot open file: " + std::strerror(err));
  }
  // The file that was opened, not the one that was checked (it may have been swapped).
  struct stat opened {};
  if (::fstat(fd, &opened) != 0 || !S_ISREG(opened.st_mode) ||
      static_cast<std::uintmax_t>(opened.st_size) > max_bytes) {
    ::close(fd);
    throw std::runtime_error(file.string() +
                             ": cannot read: changed while being opened, or not a regular file");
  }
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(file.string() + ": cannot read: " + std::strerror(err));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > max_bytes) {  // grew while being read
      ::close(fd);
      throw std::runtime_error(file.string() + ": more than the limit of " +
                               std::to_string(max_bytes >> 20) + " MiB for this kind of file");
    }
  }
  ::close(fd);
  return out;
}

}  // namespace needlelab
