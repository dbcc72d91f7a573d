#pragma once

// A small filesystem for the full-disk tests (issue "Reliability, third round"): a tmpfs of
// a few hundred KiB mounted on a fresh directory when the test runs as root (as CI does);
// otherwise the test is skipped with a message. Filled on demand to leave a given room.

#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace needlelab::testing {

class SmallDisk {
 public:
  /// Mounts a tmpfs of `kib` KiB; mounted() tells whether it worked and why() why not.
  explicit SmallDisk(int kib) {
    std::random_device rd;
    dir_ =
        std::filesystem::temp_directory_path() / ("needlelab_small_disk_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
    if (::geteuid() != 0) {
      why_ = "not root: the full-disk case needs a tmpfs of its own (CI runs it as root)";
      return;
    }
    const std::string options = "size=" + std::to_string(kib) + "k";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      why_ = std::string("cannot mount a tmpfs: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~SmallDisk() {
    if (mounted_) ::umount(dir_.c_str());
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  [[nodiscard]] bool mounted() const { return mounted_; }
  [[nodiscard]] const std::string& why() const { return why_; }
  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }

  /// Fills the disk with a ballast file until at most `free_bytes` are left.
  void leave(std::uintmax_t free_bytes) {
    const std::uintmax_t available = std::filesystem::space(dir_).available;
    if (available <= free_bytes) return;
    std::ofstream ballast(dir_ / "ballast", std::ios::binary | std::ios::app);
    const std::string block(available - free_bytes, 'b');
    ballast.write(block.data(), static_cast<std::streamsize>(block.size()));
  }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace needlelab::testing
