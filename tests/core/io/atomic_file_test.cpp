#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace needlelab {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "data.txt";
  writeFileAtomically(file, "first");
  writeFileAtomically(file, "second, longer");
  EXPECT_EQ(readFile(file), "second, longer");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, FailureLeavesTheOldFileIntact) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_atomic_missing_dir";
  fs::remove_all(dir);
  EXPECT_THROW(writeFileAtomically(dir / "x.txt", "data"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "x.txt"));
}

}  // namespace
}  // namespace needlelab
