#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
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

void setAtomicWriteFaultInjector(std::function<bool(AtomicWriteStep)> f) { injector() = std::move(f); }

void writeFileAtomically(const std::filesystem::path& file, std::string_view content) {
  // A unique temporary name in the same directory, so that rename() stays on one filesystem.
  std::random_device rd;
  const std::string tmp = file.string() + ".tmp-" + std::to_string(rd());
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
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
  // Replace, then flush the directory so that the rename itself survives a power cut.
  if (!allowed(AtomicWriteStep::kRename) || ::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "cannot replace the file", err);
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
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
    const char* what = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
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
    throw std::runtime_error(file.string() + ": cannot read: changed while being opened, or not a regular file");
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
