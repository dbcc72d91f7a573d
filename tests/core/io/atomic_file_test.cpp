#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <unistd.h>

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
  // An old file exists; the replacement fails (its target is a directory that cannot be
  // renamed over): the old one is byte for byte as it was and no temporary is left. A
  // writer that truncated the old file first would fail here.
  const fs::path dir = fs::temp_directory_path() / "needlelab_atomic_failure";
  fs::remove_all(dir);
  fs::create_directories(dir / "blocked");
  const fs::path file = dir / "data.txt";
  writeFileAtomically(file, "the old content");
  // A write that cannot complete: the destination is replaced by a non-empty directory.
  fs::create_directories(dir / "blocked" / "inside");
  EXPECT_THROW(writeFileAtomically(dir / "blocked", "new"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir / "blocked" / "inside"));
  // And a write into a directory that does not exist at all.
  EXPECT_THROW(writeFileAtomically(dir / "missing" / "x.txt", "data"), std::runtime_error);
  EXPECT_EQ(readFile(file), "the old content");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2);  // data.txt and blocked/: no temporary left behind
  fs::remove_all(dir);
}

TEST(AtomicFile, EveryFailingStepKeepsTheOldBytesAndLeavesNoTemporary) {
  // An old file exists and each step of the replacement fails in turn (through the writer's
  // seam): a writer that truncated the old file before writing would fail this.
  const fs::path dir = fs::temp_directory_path() / "needlelab_atomic_faults";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "data.txt";
  writeFileAtomically(file, "the old content");
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  for (const AtomicWriteStep step : {AtomicWriteStep::kCreate, AtomicWriteStep::kWrite,
                                     AtomicWriteStep::kSync, AtomicWriteStep::kRename}) {
    setAtomicWriteFaultInjector([step](AtomicWriteStep s) { return s != step; });
    try {
      writeFileAtomically(file, "a new content that must not appear");
      ADD_FAILURE() << "no error at step " << static_cast<int>(step);
    } catch (const std::runtime_error& e) {
      // File, cause and the system's reason.
      EXPECT_NE(std::string(e.what()).find(file.string() + ": "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("Input/output error"), std::string::npos) << e.what();
    }
    setAtomicWriteFaultInjector({});
    EXPECT_EQ(readFile(file), "the old content");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1) << "a temporary was left at step " << static_cast<int>(step);
  }
  // A successful replacement keeps the replaced file's mode.
  writeFileAtomically(file, "new");
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::remove_all(dir);
}

TEST(AtomicFile, AMissingFileIsNamedWithItsReason) {
  try {
    (void)readFile("/nonexistent/needlelab.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/needlelab.json: cannot open file: No such file"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace needlelab
