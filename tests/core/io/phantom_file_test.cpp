#include "io/phantom_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "support/fixtures.h"

namespace needlelab {
namespace {

const char* kPhantom = NEEDLELAB_PHANTOM_DIR "/prostate.json";

nlohmann::json bundled() {
  std::ifstream in(kPhantom);
  return nlohmann::json::parse(in);
}

/// The error message of parsing `text` as "bad.json", or "" if it parsed.
std::string errorOf(const std::string& text) {
  try {
    (void)parsePhantom(text, "bad.json");
  } catch (const PhantomError& e) {
    return e.what();
  }
  return "";
}
std::string errorOfJson(const nlohmann::json& j) { return errorOf(j.dump()); }

TEST(PhantomFile, LoadsTheBundledProstatePhantom) {
  const Phantom p = loadPhantom(kPhantom);
  ASSERT_EQ(p.scene.tissue.layers.size(), 5u);
  EXPECT_EQ(p.scene.tissue.layers[4].name, "prostate");
  EXPECT_DOUBLE_EQ(p.scene.tissue.layers[4].mu_pa, 3200.0);
  EXPECT_DOUBLE_EQ(p.scene.tissue.layers[1].alpha, -1.0);
  EXPECT_DOUBLE_EQ(p.scene.needle_template.x_mm, -22.0);
  EXPECT_DOUBLE_EQ(p.scene.bevel.offset_mm, -0.3);
  EXPECT_NEAR(p.scene.needle.bendingStiffnessNmm2(), 25540.0, 5.0);
  ASSERT_EQ(p.targets.size(), 12u);
  ASSERT_NE(p.findTarget(9), nullptr);
  EXPECT_DOUBLE_EQ(p.findTarget(9)->depth_mm, 69.02);
  EXPECT_DOUBLE_EQ(p.findTarget(9)->y_mm, -4.55);
  EXPECT_GE(p.organs.size(), 3u);
}

TEST(PhantomFile, EveryFieldRoundTrips) {
  // Structs compared, not text: a field that is not written or not read comes back default.
  const Phantom a = testing::everyFieldPhantom();
  ASSERT_EQ(validateScene(a.scene), "");
  ASSERT_EQ(validateTargets(a.scene, a.targets), "");
  EXPECT_EQ(parsePhantom(phantomToJson(a), "roundtrip"), a);
  const Phantom bundled = loadPhantom(kPhantom);
  EXPECT_EQ(parsePhantom(phantomToJson(bundled), "roundtrip"), bundled);
  // The fixture really differs from the defaults everywhere it should.
  EXPECT_NE(a.scene.solver, SolverParams{});
  EXPECT_NE(a.scene.needle, NeedleParams{});
}

TEST(PhantomFile, ThePlanningEntryIsOptionalFreeByDefaultAndRoundTrips) {
  // Absent: a free entry, and a free entry is not written (older NeedleLabs open the file).
  nlohmann::json j = bundled();
  j.erase("planning");
  const Phantom free = parsePhantom(j.dump(), "free.json");
  EXPECT_EQ(free.planning.entry, EntryMode::kFree);
  EXPECT_FALSE(nlohmann::json::parse(phantomToJson(free)).contains("planning"));
  // Through a hole: written, and read back.
  j["planning"] = {{"entry", "hole"}};
  const Phantom hole = parsePhantom(j.dump(), "hole.json");
  EXPECT_EQ(hole.planning.entry, EntryMode::kHole);
  const nlohmann::json written = nlohmann::json::parse(phantomToJson(hole));
  EXPECT_EQ(written["planning"], (nlohmann::json{{"entry", "hole"}}));
  EXPECT_EQ(parsePhantom(written.dump(), "again.json"), hole);
  j["planning"] = {{"entry", "free"}};
  EXPECT_EQ(parsePhantom(j.dump(), "free.json").planning.entry, EntryMode::kFree);
}

TEST(PhantomFile, SaveAndLoadRoundTripOnDisk) {
  const Phantom a = testing::everyFieldPhantom();
  const auto file = std::filesystem::temp_directory_path() / "needlelab_roundtrip.json";
  savePhantom(a, file);
  EXPECT_EQ(loadPhantom(file), a);
  std::filesystem::remove(file);
}

TEST(PhantomFile, CarriesAFormatVersionAndRefusesNewerOnes) {
  const nlohmann::json written = nlohmann::json::parse(phantomToJson(loadPhantom(kPhantom)));
  EXPECT_EQ(written["version"].get<int>(), kPhantomFormatVersion);
  // Older files (version 1 had none, and fewer solver fields) are read.
  nlohmann::json old = bundled();
  old.erase("version");
  EXPECT_EQ(errorOfJson(old), "");
  old["version"] = 1;
  EXPECT_EQ(errorOfJson(old), "");
  nlohmann::json newer = bundled();
  newer["version"] = kPhantomFormatVersion + 1;
  EXPECT_NE(errorOfJson(newer).find("bad.json: version: format version " +
                                    std::to_string(kPhantomFormatVersion + 1) +
                                    " was written by a newer NeedleLab"),
            std::string::npos)
      << errorOfJson(newer);
}

TEST(PhantomFile, ReadsEverySolverSetting) {
  // The README documents solver.split_at_contact_points; the first version refused it.
  nlohmann::json j = bundled();
  j["solver"] = {{"split_at_contact_points", true}, {"rounding_floor_factor", 4.0},
                 {"contact_tolerance_mm", 1e-8}, {"constraint_tol_mm", 1e-10}};
  const Phantom p = parsePhantom(j.dump(), "s.json");
  EXPECT_TRUE(p.scene.solver.split_at_contact_points);
  EXPECT_DOUBLE_EQ(p.scene.solver.rounding_floor_factor, 4.0);
  EXPECT_DOUBLE_EQ(p.scene.solver.contact_tolerance_mm, 1e-8);
  EXPECT_DOUBLE_EQ(p.scene.solver.constraint_tol_mm, 1e-10);
}

TEST(PhantomFile, SyntaxErrorNamesFileAndLine) {
  const std::string e = errorOf("{\n  \"name\": \"x\",\n  \"needle\": {,\n}");
  EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
}

TEST(PhantomFile, NaNLiteralIsRejected) {
  std::string text = bundled().dump();
  const std::string key = "\"mu_pa\":3200";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(), "\"mu_pa\":NaN");
  EXPECT_NE(errorOf(text).find("syntax error"), std::string::npos);
}

TEST(PhantomFile, MissingFieldIsNamed) {
  nlohmann::json j = bundled();
  j["needle"].erase("length_mm");
  EXPECT_NE(errorOfJson(j).find("bad.json: needle.length_mm: missing field"), std::string::npos)
      << errorOfJson(j);
}

TEST(PhantomFile, WrongTypeIsNamed) {
  nlohmann::json j = bundled();
  j["layers"][1]["mu_pa"] = "fifteen";
  EXPECT_NE(errorOfJson(j).find("layers[1].mu_pa: expected a number, got string"), std::string::npos)
      << errorOfJson(j);
}

TEST(PhantomFile, PhysicallyInvalidValuesAreNamed) {
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"negative thickness", [](auto& j) { j["layers"][2]["x_end_mm"] = 4.0; },
       "layers[2].x_end_mm: must be greater than x_start_mm"},
      {"negative mu", [](auto& j) { j["layers"][0]["mu_pa"] = -1.0; },
       "layers[0].mu_pa: must be >= 0"},
      {"overlap", [](auto& j) { j["layers"][3]["x_start_mm"] = 9.0; },
       "layers[3].x_start_mm: overlaps or precedes"},
      {"zero length", [](auto& j) { j["needle"]["length_mm"] = 0; },
       "needle.length_mm: 0 is outside [10, 1000] mm"},
      {"negative diameter", [](auto& j) { j["needle"]["outer_diameter_mm"] = -1.27; },
       "needle.outer_diameter_mm: -1.27 is outside [0.1, 10] mm"},
      {"bad interval", [](auto& j) { j["bevel"]["contact_interval_mm"] = 0; },
       "bevel.contact_interval_mm: 0 is outside [0.05, 10] mm"},
      // Values that used to give silently wrong answers or hang (issue "Reliability").
      {"elements below double precision", [](auto& j) { j["needle"]["element_length_mm"] = 0.015; },
       "needle.element_length_mm: 0.015 is outside [0.1, 20] mm (below 0.1 mm"},
      {"subnormal element", [](auto& j) { j["needle"]["element_length_mm"] = 1e-320; },
       "needle.element_length_mm: 9.9998"},
      {"astronomical needle", [](auto& j) { j["needle"]["length_mm"] = 1e308; },
       "needle.length_mm: 1e+308 is outside [10, 1000] mm"},
      {"bevel wider than the needle", [](auto& j) { j["bevel"]["offset_mm"] = 10.0; },
       "bevel.offset_mm: 10 is outside [-1.27, 1.27] mm"},
      {"contact points that never advance",
       [](auto& j) { j["bevel"]["contact_interval_mm"] = 1e-320; },
       "bevel.contact_interval_mm: 9.9998"},
      {"modulus 1e308", [](auto& j) { j["layers"][4]["mu_pa"] = 1e308; },
       "layers[4].mu_pa: 1e+308 is outside [0, 10000000] Pa"},
      {"alpha 1e308", [](auto& j) { j["layers"][4]["alpha"] = -1e308; },
       "layers[4].alpha: -1e+308 is outside [-30, 30]"},
      {"newton without iterations",
       [](auto& j) {
         j["solver"] = {{"max_newton_iterations", 0}};
       },
       "solver.max_newton_iterations: 0 is outside [1, 1000]"},
      {"warning below the clamp",
       [](auto& j) {
         j["tissue_model"] = {{"lambda_warn", 0.01}};
       },
       "tissue.lambda_warn: must lie in [lambda_min, 1)"},
      {"zero t_ref", [](auto& j) { j["layers"][4]["t_ref_mm"] = 0; },
       "layers[4].t_ref_mm: must be > 0"},
      {"target beyond tissue", [](auto& j) { j["targets"][0]["depth_mm"] = 90.0; },
       "targets[0].depth_mm: target 1 at 90"},
      {"duplicate target", [](auto& j) { j["targets"][1]["id"] = 1; }, "targets[1].id: duplicate"},
      {"unknown field", [](auto& j) { j["layers"][0]["mu"] = 1.0; }, "layers[0].mu: unknown field"},
      {"no layers", [](auto& j) { j["layers"] = nlohmann::json::array(); },
       "layers: at least one tissue layer"},
      {"template in tissue", [](auto& j) { j["template"]["x_mm"] = 5.0; }, "template.x_mm"},
      {"top level not object", [](auto& j) { j = nlohmann::json::array(); }, "expected an object"},
      {"unknown entry",
       [](auto& j) {
         j["planning"] = {{"entry", "grid"}};
       },
       "planning.entry: unknown entry 'grid' (accepted: free, hole)"},
      {"entry not a string",
       [](auto& j) {
         j["planning"] = {{"entry", 1}};
       },
       "planning.entry: expected a string"},
      {"unknown planning key",
       [](auto& j) {
         j["planning"] = {{"entry", "hole"}, {"holes", 3}};
       },
       "planning.holes: unknown field"},
      {"planning not an object", [](auto& j) { j["planning"] = "hole"; },
       "planning: expected an object"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = bundled();
    c.edit(j);
    const std::string e = errorOfJson(j);
    EXPECT_NE(e.find("bad.json: "), std::string::npos) << c.what << ": " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.what << ": " << e;
  }
}

TEST(PhantomFile, MissingFileIsNamed) {
  try {
    (void)loadPhantom("/nonexistent/phantom.json");
    FAIL() << "no error";
  } catch (const PhantomError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/phantom.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace needlelab

namespace needlelab {
namespace {

TEST(PhantomFile, TheDocumentedExampleParses) {
  std::ifstream in(NEEDLELAB_PHANTOM_DIR "/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto start = doc.find("```json\n");
  ASSERT_NE(start, std::string::npos);
  const auto end = doc.find("```", start + 8);
  const Phantom p = parsePhantom(doc.substr(start + 8, end - start - 8), "phantoms/README.md");
  EXPECT_EQ(p.scene.tissue.layers.size(), 2u);
  EXPECT_EQ(p.targets.size(), 1u);
  EXPECT_EQ(p.planning.entry, EntryMode::kHole);
}

}  // namespace
}  // namespace needlelab
