#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "support/small_disk.h"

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

int entriesIn(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, AFullDiskKeepsTheOldFileAndSaysWhy) {
  testing::SmallDisk disk(256);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path file = disk.path() / "report.pdf";
  writeFileAtomically(file, "%PDF- the good old report");
  disk.leave(16 * 1024);
  try {
    writeFileAtomically(file, std::string(64 * 1024, 'x'));
    ADD_FAILURE() << "a 64 KiB file was written into 16 KiB";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(readFile(file), "%PDF- the good old report");
  EXPECT_EQ(entriesIn(disk.path()), 2);  // the file and the ballast: no temporary
}

TEST(AtomicFile, FilesWrittenTogetherAreAllReplacedOrNone) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_atomic_pair";
  fs::remove_all(dir);
  fs::create_directories(dir / "csv_is_a_dir" / "inside");
  writeFileAtomically(dir / "a.pdf", "old pdf");
  // The second file cannot be replaced (a non-empty directory stands there): the first keeps
  // its old bytes, although it could have been written.
  const FileContent bad[] = {{dir / "a.pdf", "new pdf"}, {dir / "csv_is_a_dir", "new csv"}};
  EXPECT_THROW(writeFilesAtomically(bad), std::runtime_error);
  EXPECT_EQ(readFile(dir / "a.pdf"), "old pdf");
  // A failing write of the second (the seam: its create step) likewise.
  int creates = 0;
  setAtomicWriteFaultInjector([&](AtomicWriteStep s) { return s != AtomicWriteStep::kCreate || ++creates < 2; });
  const FileContent pair[] = {{dir / "a.pdf", "new pdf"}, {dir / "a.csv", "new csv"}};
  EXPECT_THROW(writeFilesAtomically(pair), std::runtime_error);
  setAtomicWriteFaultInjector({});
  EXPECT_EQ(readFile(dir / "a.pdf"), "old pdf");
  EXPECT_FALSE(fs::exists(dir / "a.csv"));
  EXPECT_EQ(entriesIn(dir), 2);  // a.pdf and the directory: no temporary
  writeFilesAtomically(pair);
  EXPECT_EQ(readFile(dir / "a.pdf"), "new pdf");
  EXPECT_EQ(readFile(dir / "a.csv"), "new csv");
  fs::remove_all(dir);
}

TEST(StagedDirectory, ReplacesTheOldOutputsWholeOnlyAtCommit) {
  const fs::path top = fs::temp_directory_path() / "needlelab_staged";
  fs::remove_all(top);
  fs::create_directories(top / "out" / "runs");
  writeFileAtomically(top / "out" / "summary.csv", "old summary");
  writeFileAtomically(top / "out" / "manifest.json", "an old campaign's manifest");
  writeFileAtomically(top / "out" / "runs" / "9_point_data_s0.csv", "old run");
  {
    StagedDirectory staged(top / "out");
    writeFileAtomically(staged.path() / "summary.csv", "new summary");
    // Until commit the old outputs are all there, untouched.
    EXPECT_EQ(readFile(top / "out" / "summary.csv"), "old summary");
    staged.commit();
  }
  // After it: exactly the new outputs (no old manifest or run beside them), no temporary.
  EXPECT_EQ(readFile(top / "out" / "summary.csv"), "new summary");
  EXPECT_FALSE(fs::exists(top / "out" / "manifest.json"));
  EXPECT_FALSE(fs::exists(top / "out" / "runs"));
  EXPECT_EQ(entriesIn(top), 1);
  // Not committed (a failure, an exception): the old outputs stay, the temporary goes.
  {
    StagedDirectory staged(top / "out");
    writeFileAtomically(staged.path() / "summary.csv", "half a study");
  }
  EXPECT_EQ(readFile(top / "out" / "summary.csv"), "new summary");
  EXPECT_EQ(entriesIn(top), 1);
  // A new directory appears only at commit.
  {
    StagedDirectory staged(top / "fresh/");
    writeFileAtomically(staged.path() / "summary.md", "x");
    EXPECT_FALSE(fs::exists(top / "fresh"));
    staged.commit();
  }
  EXPECT_EQ(readFile(top / "fresh" / "summary.md"), "x");
  fs::remove_all(top);
}

TEST(StagedDirectory, RefusesADirectoryWithSomeoneElsesFiles) {
  const fs::path top = fs::temp_directory_path() / "needlelab_staged_refuse";
  fs::remove_all(top);
  fs::create_directories(top / "home");
  writeFileAtomically(top / "home" / "thesis.tex", "years of work");
  try {
    StagedDirectory staged(top / "home");
    ADD_FAILURE() << "a directory with a user's file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds 'thesis.tex'"), std::string::npos) << e.what();
  }
  writeFileAtomically(top / "a_file", "x");
  EXPECT_THROW(StagedDirectory(top / "a_file"), std::runtime_error);
  EXPECT_THROW(StagedDirectory(top / "a_file" / "out"), std::runtime_error);  // a file as its parent
  {
    // Missing parents are made, as mkdir -p would (a cluster's shards/K), at the first write.
    StagedDirectory staged(top / "shards" / "3");
    EXPECT_FALSE(fs::exists(top / "shards"));
    writeFileAtomically(staged.path() / "samples.csv", "x");
    staged.commit();
  }
  EXPECT_EQ(readFile(top / "shards" / "3" / "samples.csv"), "x");
  {
    // And relative to the working directory.
    const fs::path cwd = fs::current_path();
    fs::current_path(top);
    StagedDirectory staged(fs::path("relative") / "1");
    writeFileAtomically(staged.path() / "samples.csv", "y");
    staged.commit();
    fs::current_path(cwd);
  }
  EXPECT_EQ(readFile(top / "relative" / "1" / "samples.csv"), "y");
  EXPECT_THROW(StagedDirectory("."), std::runtime_error);
  EXPECT_EQ(readFile(top / "home" / "thesis.tex"), "years of work");
  fs::remove_all(top);
}

TEST(OutputChecks, AnOutputNeverReplacesAnInput) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_output_checks";
  fs::remove_all(dir);
  fs::create_directories(dir / "shard0");
  writeFileAtomically(dir / "p.json", "{}");
  fs::create_symlink(dir / "p.json", dir / "link.json");
  fs::create_hard_link(dir / "p.json", dir / "hard.json");
  const std::vector<NamedPath> phantom{{"--phantom", dir / "p.json"}};
  EXPECT_THROW(checkOutputSpareInputs("--out", dir / "p.json", phantom), std::invalid_argument);
  EXPECT_THROW(checkOutputSpareInputs("--out", dir / "link.json", phantom), std::invalid_argument);
  EXPECT_THROW(checkOutputSpareInputs("--out", dir / "hard.json", phantom), std::invalid_argument);
  EXPECT_THROW(checkOutputSpareInputs("--out", dir / "." / "p.json", phantom), std::invalid_argument);
  EXPECT_NO_THROW(checkOutputSpareInputs("--out", dir / "q.json", phantom));
  // Directories: an output that holds an input, or lies inside one.
  EXPECT_THROW(checkOutputSpareInputs("--out", dir, phantom), std::invalid_argument);
  const std::vector<NamedPath> shard{{"a shard", dir / "shard0"}};
  EXPECT_THROW(checkOutputSpareInputs("--out", dir / "shard0", shard), std::invalid_argument);
  EXPECT_THROW(checkOutputSpareInputs("--out", dir / "shard0" / "merged", shard), std::invalid_argument);
  EXPECT_NO_THROW(checkOutputSpareInputs("--out", dir / "merged", shard));
  try {
    checkOutputSpareInputs("--out", dir / "link.json", phantom);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is the input of --phantom"), std::string::npos) << e.what();
  }
  // Names: the format's extension, an existing directory.
  EXPECT_THROW(checkOutputFileName("--out", dir / "p.png", {".pdf"}), std::invalid_argument);
  EXPECT_THROW(checkOutputFileName("--out", dir / "nowhere" / "p.pdf", {".pdf"}), std::invalid_argument);
  EXPECT_NO_THROW(checkOutputFileName("--out", dir / "P.PDF", {".pdf"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace needlelab
