// Hostile input: special files, malformed documents, extreme values. Every case is refused
// with the file and the cause named, never read for ever, never silently accepted. The
// input files are in tests/core/io/hostile/ or made here (FIFOs, big files).
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/measurements_csv.h"
#include "io/monte_carlo_files.h"
#include "io/numbers.h"
#include "io/phantom_file.h"
#include "io/session_file.h"
#include "support/fixtures.h"

namespace needlelab {
namespace {

namespace fs = std::filesystem;
const fs::path kHostile = fs::path(NEEDLELAB_PHANTOM_DIR) / "../tests/core/io/hostile";

std::string phantomError(const fs::path& file) {
  try {
    (void)loadPhantom(file);
  } catch (const PhantomError& e) {
    return e.what();
  }
  return "";
}

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("needlelab_hostile_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(HostileFiles, SpecialFilesAreRefusedAtOnceByName) {
  const fs::path fifo = dir_ / "pipe.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(phantomError(fifo).find("pipe.json: cannot read: a FIFO (named pipe), not a regular file"),
            std::string::npos);  // and did not block: the test is still running
  EXPECT_NE(phantomError("/dev/zero").find("/dev/zero: cannot read: a device"), std::string::npos);
  EXPECT_NE(phantomError(dir_).find("cannot read: a directory"), std::string::npos);
  EXPECT_NE(phantomError(dir_ / "missing.json").find("missing.json: cannot open file: No such file or directory"),
            std::string::npos);
  const fs::path loop = dir_ / "loop.json";
  fs::create_symlink(loop, loop);
  EXPECT_NE(phantomError(loop).find("Too many levels of symbolic links"), std::string::npos) << phantomError(loop);
}

TEST_F(HostileFiles, DocumentsLargerThanTheLimitAreRefusedBeforeReading) {
  const fs::path big = dir_ / "big.json";
  {
    std::ofstream out(big);
    out << std::string(kMaxDocumentBytes + 1, ' ');
  }
  EXPECT_NE(phantomError(big).find("more than the limit of 16 MiB"), std::string::npos) << phantomError(big);
}

TEST(HostileDocuments, StrictJsonNamesFileAndPlace) {
  struct Case {
    const char* file;
    const char* expect;
  };
  const Case cases[] = {
      {"trailing_nul.json", "trailing_nul.json: line"},
      {"duplicate_key.json", "the key \"length_mm\" appears twice in one object"},
      {"number_overflow.json", "the number 1e400 is beyond the range of a double"},
      {"deep_nesting.json", "nested deeper than 64 levels"},
      {"element_length_tiny.json", "needle.element_length_mm: 0.015 is outside [0.1, 20] mm"},
      {"contact_interval_subnormal.json", "bevel.contact_interval_mm: 9.9998"},
      {"bevel_offset_10.json", "bevel.offset_mm: 10 is outside [-1.27, 1.27] mm"},
      {"needle_length_1e308.json", "needle.length_mm: 1e+308 is outside [10, 1000] mm"},
      {"target_id_too_big.json", "targets[0].id: integer out of range (4294967297)"},
      // In range, but the template stands behind the needle's base: it never holds the needle.
      {"template_behind_base.json",
       "template.x_mm: -500 mm lies behind the needle's base (-170 mm at the start of an "
       "insertion"},
      {"target_y_1e12.json", "targets[0].y_mm: target 1 at 1e+12 mm is outside [-100, 100] mm"},
  };
  for (const Case& c : cases) {
    const std::string e = phantomError(kHostile / c.file);
    EXPECT_NE(e.find(c.file), std::string::npos) << c.file << ": " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.file << ": " << e;
  }
}

TEST(HostileDocuments, AMillionOpenBracketsAreRefusedWithoutKeepingThem) {
  try {
    (void)parsePhantom(std::string(1'000'000, '['), "deep.json");
    ADD_FAILURE() << "accepted";
  } catch (const PhantomError& e) {
    EXPECT_NE(std::string(e.what()).find("deep.json: nested deeper than 64 levels"), std::string::npos) << e.what();
  }
}

// Counts are bounded (phantom.h): one more than each limit is refused with the field, the
// count and the limit; at the limit the file loads, and nothing is lost or merged.
TEST(HostileDocuments, CountsBeyondTheLimitsAreRefusedAndAtTheLimitsRead) {
  const Phantom prostate = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  const auto withTargets = [&](std::size_t n) {
    Phantom p = prostate;
    p.targets.clear();
    for (std::size_t i = 0; i < n; ++i) {
      p.targets.push_back(Target{static_cast<int>(i) + 1, "", 30.0 + 0.001 * static_cast<double>(i), -1.0, 0.0, false});
    }
    return p;
  };
  const Phantom at_limit = parsePhantom(phantomToJson(withTargets(kMaxTargets)), "many.json");
  ASSERT_EQ(at_limit.targets.size(), kMaxTargets);
  EXPECT_EQ(at_limit.targets.back().id, static_cast<int>(kMaxTargets));
  const auto refusal = [](const std::string& text) {
    try {
      (void)parsePhantom(text, "many.json");
    } catch (const PhantomError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal(phantomToJson(withTargets(kMaxTargets + 1)))
                .find("many.json: targets: 10001 targets, more than the limit of 10000"),
            std::string::npos);
  // The same limit holds for targets added in the window (validateTargets).
  EXPECT_NE(validateTargets(prostate.scene, withTargets(kMaxTargets + 1).targets).find("more than the limit"),
            std::string::npos);

  Phantom layers = prostate;
  layers.scene.tissue.layers.clear();
  for (std::size_t i = 0; i <= kMaxLayers; ++i) {
    Layer l = prostate.scene.tissue.layers.back();
    l.x_start_mm = 0.05 * static_cast<double>(i);
    l.x_end_mm = l.x_start_mm + 0.05;
    layers.scene.tissue.layers.push_back(l);
  }
  layers.targets.clear();
  EXPECT_NE(refusal(phantomToJson(layers)).find("layers: 1001 layers, more than the limit of 1000"), std::string::npos)
      << refusal(phantomToJson(layers));

  Phantom organs = prostate;
  organs.organs.assign(kMaxOrgans + 1, prostate.organs.front());
  EXPECT_NE(refusal(phantomToJson(organs)).find("organs: 101 organs, more than the limit of 100"), std::string::npos);
  Phantom outline = prostate;
  outline.organs.resize(1);
  outline.organs[0].outline_mm.assign(kMaxOutlinePoints + 1, {50.0, 0.0});
  EXPECT_NE(refusal(phantomToJson(outline)).find("organs[0].outline_mm: 100001 points, more than the limit of 100000"),
            std::string::npos);
  outline.organs[0].outline_mm.resize(kMaxOutlinePoints);
  EXPECT_EQ(parsePhantom(phantomToJson(outline), "o.json").organs[0].outline_mm.size(), kMaxOutlinePoints);
}

// The strict check stays exact on big documents: a duplicate key in the last of 10⁵ objects
// is still found (named by the key: nlohmann's SAX interface gives keys no position).
TEST(HostileDocuments, ADuplicateKeyInTheLastOfManyObjectsIsFound) {
  std::string text = "[";
  for (int i = 0; i < 100000; ++i) text += "{\"a\":1,\"b\":2},\n";
  text += "{\"a\":1,\"a\":2}]";
  EXPECT_EQ(checkStrictJson(text, 64), "the key \"a\" appears twice in one object");
  // Keys may repeat across sibling and nested objects.
  EXPECT_EQ(checkStrictJson(R"({"a":{"a":1,"b":{"a":2}},"b":[{"a":1},{"a":2}]})", 64), "");
  EXPECT_EQ(checkStrictJson("{\"x\": 1} 2", 64).rfind("JSON syntax error at line 1, column 10", 0), 0u)
      << checkStrictJson("{\"x\": 1} 2", 64);
  EXPECT_EQ(checkStrictJson("[1,\n 1e400]", 64), "line 2, column 2: the number 1e400 is beyond the range of a double");
  // The number's own place, not an earlier copy of its text.
  EXPECT_EQ(checkStrictJson(R"({"s": "1e400", "n": 1e400})", 64).rfind("line 1, column 21: the number 1e400", 0), 0u)
      << checkStrictJson(R"({"s": "1e400", "n": 1e400})", 64);
  // Nesting: 64 levels are read, 65 refused (objects and arrays alike).
  const auto nested = [](int levels) {
    std::string t;
    for (int i = 0; i < levels; ++i) t += i % 2 ? "[" : "{\"k\":";
    t += "1";
    for (int i = levels - 1; i >= 0; --i) t += i % 2 ? "]" : "}";
    return t;
  };
  EXPECT_EQ(checkStrictJson(nested(64), 64), "");
  EXPECT_EQ(checkStrictJson(nested(65), 64), "nested deeper than 64 levels");
}

TEST(HostileDocuments, SessionsAreStrictToo) {
  for (const auto& [file, expect] : {std::pair{"session_unknown_key.nlsession", "unknwon_field: unknown field"},
                                     std::pair{"session_bad_stop.nlsession", "runs[0].stop"}}) {
    try {
      (void)loadSession(kHostile / file);
      ADD_FAILURE() << file << ": accepted";
    } catch (const SessionError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

TEST(HostileCsv, SpreadsheetConventionsAreReadAndExtremesRefused) {
  const Phantom phantom = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  const Scene& scene = phantom.scene;
  // A BOM (as Excel writes), CR-only and CRLF endings, an indented comment: all read.
  for (const std::string& text : {std::string("\xEF\xBB\xBF") + "depth_mm,y_mm\n30,-1\n",
                                 std::string("depth_mm,y_mm\r30,-1\r40,-1.5\r"),
                                 std::string("depth_mm,y_mm\r\n  # measured by hand\r\n30,-1\r\n")}) {
    const MeasurementSet m = parseMeasurements(text, "m.csv", scene);
    EXPECT_GE(m.points.size(), 1u);
    EXPECT_DOUBLE_EQ(m.points[0].y_mm, -1.0);
  }
  // A subnormal is a number; hexadecimal and overflowing ones are not.
  EXPECT_EQ(parseDecimal("1e-320").value_or(1.0) > 0.0, true);
  EXPECT_LT(parseDecimal("1e-320").value_or(1.0), 1e-300);
  EXPECT_FALSE(parseDecimal("0x10"));
  EXPECT_FALSE(parseDecimal("1e400"));
  for (const auto& [text, expect] :
       {std::pair{"depth_mm,y_mm\n30,-1e308\n", "y_mm -1000000"},
        std::pair{"depth_mm,y_mm,slope\n30,-1,1e308\n", "slope"},
        std::pair{"depth_mm,y_mm,y_entry_mm\n30,-1,1e308\n", "y_entry_mm"},
        std::pair{"depth_mm,y_mm\n30,0x10\n", "is not a finite decimal number"},
        std::pair{"depth_mm,y_mm,insertion\n30,-1,1e10\n", "column 'insertion': must be an integer"}}) {
    try {
      (void)parseMeasurements(text, "m.csv", scene);
      ADD_FAILURE() << text << ": accepted";
    } catch (const MeasurementError& e) {
      EXPECT_NE(std::string(e.what()).find("m.csv:2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

TEST_F(HostileFiles, AFailedSaveKeepsTheOldFileItsModeAndTheCause) {
  const fs::path file = dir_ / "keep.json";
  writeFileAtomically(file, "old");
  ::chmod(file.c_str(), 0640);
  for (const AtomicWriteStep step : {AtomicWriteStep::kCreate, AtomicWriteStep::kWrite, AtomicWriteStep::kSync,
                                     AtomicWriteStep::kRename}) {
    setAtomicWriteFaultInjector([step](AtomicWriteStep s) { return s != step; });
    try {
      writeFileAtomically(file, "new content");
      ADD_FAILURE() << "step " << static_cast<int>(step) << ": no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("keep.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("Input/output error"), std::string::npos) << e.what();
    }
    setAtomicWriteFaultInjector({});
    EXPECT_EQ(readFile(file), "old");
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
    EXPECT_EQ(entries, 1u) << "a temporary file was left";
  }
  writeFileAtomically(file, "new");
  EXPECT_EQ(readFile(file), "new");
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's mode is kept
}

// A shard's samples.csv is input like any other: a flag of 7, a negative distance, a target
// or controller the campaign does not have, a run given twice are refused with the file, the
// line and the column (the merge counted success=7 as 1 and took pass_distance_mm -3).
TEST_F(HostileFiles, ShardRowsAreValidatedNamingFileLineAndColumn) {
  MonteCarloSpec spec;
  spec.study.target_ids = {9};
  spec.study.tasks = {Task::kPointStabilization};
  spec.study.controllers = {"none"};
  spec.samples = 2;
  spec.runs = MonteCarloSpec::KeepRuns::kNone;
  const Phantom phantom = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  const fs::path shard = dir_ / "shard";
  writeMonteCarlo(runMonteCarlo(phantom, spec), spec, phantom, "prostate.json", shard);
  const std::string good = readFile(shard / "samples.csv");
  ASSERT_EQ(mergeShards({shard}, dir_ / "merged"), 2);  // as written, it merges
  fs::remove_all(dir_ / "merged");
  // Row 2 of the file (line 3), one field at a time.
  const auto lines = [&] {
    std::vector<std::string> out;
    std::istringstream in(good);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }();
  ASSERT_EQ(lines.size(), 3u);
  const auto withField = [&](std::size_t column, const std::string& value) {
    std::vector<std::string> cells;
    std::istringstream in(lines[2]);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    cells.at(column) = value;
    std::string row;
    for (std::size_t i = 0; i < cells.size(); ++i) row += (i ? "," : "") + cells[i];
    return lines[0] + "\n" + lines[1] + "\n" + row + "\n";
  };
  const auto mergeError = [&](const std::string& text) {
    writeFileAtomically(shard / "samples.csv", text);
    try {
      (void)mergeShards({shard}, dir_ / "merged");
    } catch (const CampaignError& e) {
      return std::string(e.what());
    }
    return std::string("merged");
  };
  const std::string at = (shard / "samples.csv").string() + ":3: ";
  struct Case {
    std::size_t column;
    const char* value;
    const char* expect;
  };
  const Case cases[] = {
      {4, "7", "column 'success': 7 is not 0 or 1"},
      {13, "step-limit", "column 'success': 1 contradicts stop_reason 'step-limit'"},
      {8, "-3", "column 'pass_distance_mm': -3 is negative"},
      {6, "-0.5", "column 'final_err_mm': -0.5 is negative"},
      {9, "2", "column 'hit': 2 is not 0 or 1"},
      {10, "-1", "column 'p_base': -1 is negative"},
      {12, "1.5", "column 'min_stretch': 1.5 is outside [0, 1]"},
      {5, "-4", "column 'steps': -4 is negative"},
      {0, "7", "column 'sample': 7 is not below the campaign's 2 samples"},
      {0, "0", "the run of sample 0, target 9, point, none is also on line 2"},
      {1, "4", "column 'target': 4 is not a target of the campaign"},
      {3, "data", "column 'controller': 'data' is not a controller of the campaign"},
  };
  for (const Case& c : cases) {
    const std::string e = mergeError(withField(c.column, c.value));
    EXPECT_NE(e.find(at + c.expect), std::string::npos) << c.expect << "\n" << e;
    EXPECT_FALSE(fs::exists(dir_ / "merged")) << c.expect;
  }
  // A hit that its pass distance contradicts (the lesion radius is 5 mm).
  const std::string far = withField(8, "6");
  const std::string e = mergeError(far);
  EXPECT_NE(e.find(at + "column 'hit'"), std::string::npos) << e;
}

TEST_F(HostileFiles, NotesAreReadWithTheDocumentsStrictReader) {
  auto notesError = [](const fs::path& file) {
    try {
      (void)loadNotes(file);
    } catch (const SessionError& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  const fs::path fifo = dir_ / "notes.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(notesError(fifo).find("notes.fifo: cannot read: a FIFO"), std::string::npos)
      << notesError(fifo);
  EXPECT_NE(notesError("/dev/zero").find("/dev/zero: cannot read: a device"), std::string::npos);
  const fs::path big = dir_ / "big.txt";
  std::ofstream(big) << std::string(kMaxNotesBytes + 1, 'x');
  EXPECT_NE(notesError(big).find("big.txt: 1048577 bytes, more than the limit of 1 MiB"),
            std::string::npos)
      << notesError(big);
  EXPECT_NE(notesError(kHostile / "notes_latin1.txt")
                .find("notes_latin1.txt: line 3, column 4: not UTF-8 text (the byte 0xE9)"),
            std::string::npos)
      << notesError(kHostile / "notes_latin1.txt");
  // Overlong forms, surrogates and a cut character are not UTF-8 either; the rest is read.
  for (const std::string bad : {"\xC0\xAF", "\xED\xA0\x80", "ok \xE2\x82", "\xF4\x90\x80\x80"}) {
    std::ofstream(dir_ / "bad.txt", std::ios::trunc | std::ios::binary) << bad;
    EXPECT_NE(notesError(dir_ / "bad.txt").find("not UTF-8 text"), std::string::npos)
        << notesError(dir_ / "bad.txt");
  }
  std::ofstream(dir_ / "good.txt", std::ios::binary)
      << "Title \xE2\x80\x94 \xF0\x9F\x92\x89\n\nText.\n\n  ";
  EXPECT_EQ(loadNotes(dir_ / "good.txt"), "Title \xE2\x80\x94 \xF0\x9F\x92\x89\n\nText.");
}

TEST_F(HostileFiles, ASessionThatCouldNotBeOpenedAgainIsNotWritten) {
  const fs::path file = dir_ / "s.nlsession";
  Session s;
  s.phantom = loadPhantom(fs::path(NEEDLELAB_PHANTOM_DIR) / "prostate.json");
  s.selected_target = 1;
  saveSession(s, file);
  const std::string before = readFile(file);
  auto saveError = [&](const Session& bad) {
    try {
      saveSession(bad, file);
    } catch (const SessionError& e) {
      return std::string(e.what());
    }
    return std::string("written");
  };
  Session latin1 = s;
  latin1.notes = "Caf\xE9";
  EXPECT_NE(saveError(latin1).find("s.nlsession: not written: a text of the session is not UTF-8"),
            std::string::npos)
      << saveError(latin1);
  Session big = s;
  big.notes = std::string(kMaxDocumentBytes, 'x');
  EXPECT_NE(saveError(big).find("s.nlsession: not written: the session would be"),
            std::string::npos)
      << saveError(big);
  EXPECT_EQ(readFile(file), before);  // the old file as it was
}

TEST(HostileDocuments, ASessionWhoseNotesAreNotUtf8NamesTheFileAndTheCause) {
  try {
    (void)loadSession(kHostile / "session_latin1_notes.nlsession");
    ADD_FAILURE() << "accepted";
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("session_latin1_notes.nlsession: line 44, column "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("not UTF-8 text"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace needlelab
