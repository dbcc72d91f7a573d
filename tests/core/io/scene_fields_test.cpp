// The field tables of the scene's records (sim/scene_fields.h) against the records and
// against each consumer in core: a field without its row, or a row the phantom file or the
// range check drops, fails here. (The phantom editor's and Python's use of the tables is
// tested in main_window_test and test_needlelab.py.)

#include "sim/scene_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "io/atomic_file.h"
#include "io/phantom_file.h"
#include "support/field_count.h"
#include "support/fixtures.h"
#include "support/nudge.h"

namespace needlelab {
namespace {

/// A record's table and where the record is in a phantom and in its file.
template <class R>
struct Record {
  const char* path;  ///< "needle.", "layers[1]."
  std::span<const RecordField<R>> fields;
  std::function<R&(Phantom&)> of;
  std::function<nlohmann::json&(nlohmann::json&)> in_file;
  std::size_t other_members = 0;  ///< Members that are not the table's (TissueParams' layers).
};

std::string errorOf(const nlohmann::json& doc) {
  try {
    (void)parsePhantom(doc.dump(), "f.json");
  } catch (const PhantomError& e) {
    return e.what();
  }
  return "";
}

template <class R>
void checkTable(const Record<R>& rec) {
  SCOPED_TRACE(rec.path);
  EXPECT_EQ(rec.fields.size() + rec.other_members, testing::fieldCount<R>())
      << "a field of the record has no row in its table (sim/scene_fields.cpp)";
  std::set<std::string> keys;
  for (std::size_t i = 0; i < rec.fields.size(); ++i) {
    const RecordField<R>& f = rec.fields[i];
    EXPECT_TRUE(keys.insert(f.key).second) << f.key;
    EXPECT_GT(std::strlen(f.label), 0u) << f.key;
    EXPECT_GT(std::strlen(f.help), 0u) << f.key;
    for (std::size_t k = 0; k < i; ++k) EXPECT_FALSE(rec.fields[k].member == f.member) << f.key;
  }
}

template <class R>
void checkFile(const Record<R>& rec) {
  SCOPED_TRACE(rec.path);
  for (const RecordField<R>& f : rec.fields) {
    // A value of its own in this field alone comes back from the file.
    Phantom p = testing::everyFieldPhantom();
    ASSERT_TRUE(testing::nudgeField(p.scene, rec.of(p), f)) << f.key << ": no valid other value";
    const Phantom back = parsePhantom(phantomToJson(p), "f.json");
    std::visit([&](auto m) { EXPECT_TRUE(rec.of(const_cast<Phantom&>(back)).*m == rec.of(p).*m); },
               f.member);
    EXPECT_EQ(back, p) << f.key;

    nlohmann::json doc = phantomJson(testing::everyFieldPhantom(), {});
    const std::string at = std::string(rec.path) + f.key;
    if (f.in_file == InFile::kRequired) {
      nlohmann::json without = doc;
      rec.in_file(without).erase(std::string(f.key));
      EXPECT_NE(errorOf(without).find("f.json: " + at + ": missing field"), std::string::npos)
          << errorOf(without);
    }
    // Its range is checked, naming the file and the field.
    if (f.range) {
      for (const double bad : {f.range->max + std::abs(f.range->max) + 1.0,
                               f.range->min - std::abs(f.range->min) - 1.0}) {
        nlohmann::json out = doc;
        rec.in_file(out)[f.key] = std::holds_alternative<int R::*>(f.member)
                                      ? nlohmann::json(static_cast<int>(bad))
                                      : nlohmann::json(bad);
        EXPECT_EQ(errorOf(out).rfind("f.json: " + at + ": ", 0), 0u)
            << at << " = " << bad << ": " << errorOf(out);
      }
    }
    // A key the table does not know is refused.
    nlohmann::json typo = doc;
    rec.in_file(typo)[std::string(f.key) + "x"] = 1;
    EXPECT_NE(errorOf(typo).find("f.json: " + at + "x: unknown field"), std::string::npos);
  }
}

template <class R>
void checkDocumented(const Record<R>& rec, const std::string& readme) {
  for (const RecordField<R>& f : rec.fields) {
    EXPECT_NE(readme.find(f.key), std::string::npos)
        << rec.path << f.key << " is not in phantoms/README.md";
  }
}

template <class F>
void eachRecord(F&& check) {
  using J = nlohmann::json;
  check(Record<NeedleParams>{"needle.", needleFields(),
                             [](Phantom& p) -> NeedleParams& { return p.scene.needle; },
                             [](J& j) -> J& { return j["needle"]; }});
  check(Record<TemplateParams>{"template.", templateFields(),
                               [](Phantom& p) -> TemplateParams& { return p.scene.needle_template; },
                               [](J& j) -> J& { return j["template"]; }});
  check(Record<BevelParams>{"bevel.", bevelFields(),
                            [](Phantom& p) -> BevelParams& { return p.scene.bevel; },
                            [](J& j) -> J& { return j["bevel"]; }});
  check(Record<TissueParams>{"tissue_model.", tissueModelFields(),
                             [](Phantom& p) -> TissueParams& { return p.scene.tissue; },
                             [](J& j) -> J& { return j["tissue_model"]; }, 1});
  check(Record<SolverParams>{"solver.", solverFields(),
                             [](Phantom& p) -> SolverParams& { return p.scene.solver; },
                             [](J& j) -> J& { return j["solver"]; }});
  check(Record<Layer>{"layers[1].", layerFields(),
                      [](Phantom& p) -> Layer& { return p.scene.tissue.layers[1]; },
                      [](J& j) -> J& { return j["layers"][1]; }});
}

TEST(SceneFields, EachTableHoldsEveryFieldOfItsRecordOnce) {
  eachRecord([](const auto& rec) { checkTable(rec); });
}

TEST(SceneFields, EveryRowRoundTripsThroughThePhantomFileAndItsRangeIsChecked) {
  eachRecord([](const auto& rec) { checkFile(rec); });
}

TEST(SceneFields, EveryKeyIsDocumented) {
  const std::string readme = readFile(NEEDLELAB_PHANTOM_DIR "/README.md");
  eachRecord([&](const auto& rec) { checkDocumented(rec, readme); });
}

}  // namespace
}  // namespace needlelab
