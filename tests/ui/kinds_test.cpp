// Every kind of the registries (controllers, sensors, tip filters, variation terms) through
// every surface that lists it: the command line parses its name and its --help lists it,
// the panels offer it, a session written with it reads back with it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <filesystem>
#include <sstream>

#include "cli.h"
#include "control/registry.h"
#include "control/sensor.h"
#include "control/tip_filter.h"
#include "document.h"
#include "io/phantom_file.h"
#include "io/session_file.h"
#include "panels/controller_panel.h"
#include "panels/pick_list.h"
#include "panels/robustness_panel.h"
#include "panels/study_panel.h"
#include "study/variation.h"

namespace needlelab {
namespace {

std::string cliOut(const std::vector<std::string>& args, int* status = nullptr) {
  std::ostringstream out, err;
  const int s = cli::run(args, out, err);
  if (status) *status = s;
  return out.str() + err.str();
}

/// The study names in a kind's `names`: "mech*S (S > 0)" as "mech*1.25".
std::vector<std::string> exampleNames(const ControllerKind& k) {
  std::vector<std::string> out;
  std::string_view names = k.names;
  while (!names.empty()) {
    const std::size_t comma = std::min(names.find(", "), names.size());
    std::string name(names.substr(0, comma));
    names.remove_prefix(std::min(comma + 2, names.size()));
    if (const std::size_t paren = name.find(" ("); paren != std::string::npos) name.resize(paren);
    if (const std::size_t s = name.find('S'); s != std::string::npos) name.replace(s, 1, "1.25");
    out.push_back(name);
  }
  return out;
}

/// A session written by `needlelab session` with these options, read back.
Session sessionWith(const std::vector<std::string>& options) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("kinds_test_" + std::to_string(::getpid()) + ".nlsession");
  std::vector<std::string> args = {"session", "--out", file.string()};
  args.insert(args.end(), options.begin(), options.end());
  int status = -1;
  const std::string out = cliOut(args, &status);
  EXPECT_EQ(status, 0) << out;
  Session s = loadSession(file);
  std::filesystem::remove(file);
  return s;
}

bool comboOffers(QComboBox* combo, const QString& text) { return combo && combo->findText(text) >= 0; }

class KindsSurfaces : public ::testing::Test {
 protected:
  ui::Document doc_;
  ui::ControllerPanel controller_{&doc_};
  ui::StudyPanel study_{&doc_};
  ui::RobustnessPanel robustness_{&doc_};
  std::string study_help_ = cliOut({"study", "--help"});
  std::string session_help_ = cliOut({"session", "--help"});
};

TEST_F(KindsSurfaces, EveryControllerKind) {
  QComboBox* kinds = nullptr;
  for (QComboBox* c : controller_.findChildren<QComboBox*>()) {
    if (c->findData(QString("data")) >= 0) kinds = c;
  }
  ASSERT_NE(kinds, nullptr);
  EXPECT_EQ(kinds->count(), static_cast<int>(controllerKinds().size()));
  for (const ControllerKind& k : controllerKinds()) {
    EXPECT_GE(kinds->findData(QString(k.id)), 0) << k.id;
    EXPECT_EQ(familyInfo(k.family).family, k.family) << k.id;
    EXPECT_NE(study_help_.find(k.names), std::string::npos) << k.id << "\n" << study_help_;
    EXPECT_NE(study_help_.find(k.summary), std::string::npos) << k.id;
    EXPECT_NE(session_help_.find(k.names), std::string::npos) << k.id;
    // Every study name is an entry of the Study and Robustness tabs' lists ("mech*S" with S).
    for (QString name : QString(k.names).split(", ")) {
      name = name.section(" (", 0, 0);
      for (ui::PickList* list : {study_.controllersField(), robustness_.controllersField()}) {
        QCheckBox* box = list->checkBox(name);
        ASSERT_NE(box, nullptr) << name.toStdString();
        EXPECT_TRUE(box->toolTip().contains(QString(k.summary))) << k.id;
        EXPECT_EQ(list->parameterField(name) != nullptr, name.contains("*S")) << name.toStdString();
      }
    }
    for (const std::string& name : exampleNames(k)) {
      const ControllerSettings parsed = controllerByName(name);
      EXPECT_EQ(parsed.kind, k.id) << name;
      const Session s = sessionWith({"--controller", name});
      EXPECT_EQ(s.controller.kind, k.id) << name;
      EXPECT_EQ(controllerName(s.controller), name);
      EXPECT_EQ(s.controller, parsed) << name;
    }
  }
}

TEST_F(KindsSurfaces, EverySensorFilterAndVariation) {
  auto* sensor = qobject_cast<QComboBox*>(controller_.fieldEditor("sensor"));
  auto* filter = qobject_cast<QComboBox*>(controller_.fieldEditor("filter"));
  ASSERT_TRUE(sensor && filter);
  for (const SensorKind& k : sensorKinds()) {
    EXPECT_NE(study_help_.find(std::string(k.syntax) + ": " + k.summary), std::string::npos) << k.id;
    QCheckBox* box = robustness_.sensorField()->checkBox(QString(k.syntax));
    ASSERT_NE(box, nullptr) << k.syntax;
    EXPECT_TRUE(box->toolTip().contains(QString(k.summary))) << k.id;
    int offered = 0;
    for (const SettingChoice& c : sensorChoices().values) {
      if (c.value != k.id && !c.value.starts_with(std::string(k.id) + ":")) continue;
      ++offered;
      const QString spec = QString::fromStdString(c.value);
      EXPECT_TRUE(comboOffers(sensor, spec)) << c.value;
      // The list takes it as an entry with its parameters (nothing left to the other field).
      robustness_.sensorField()->setText(spec);
      EXPECT_EQ(robustness_.sensorField()->text(), spec);
      EXPECT_TRUE(robustness_.sensorField()->otherField()->text().isEmpty()) << c.value;
      EXPECT_EQ(validateSensorSpec(c.value), "") << c.value;
      EXPECT_NE(makeSensor(c.value), nullptr);
      EXPECT_EQ(sessionWith({"--set", "sensor=" + c.value}).controller.sensor, c.value);
    }
    EXPECT_GE(offered, 1) << k.id << " has no example the window offers";
  }
  for (const TipFilterKindInfo& f : tipFilterKinds()) {
    EXPECT_NE(study_help_.find(std::string(f.id) + ": " + f.summary), std::string::npos) << f.id;
    EXPECT_TRUE(comboOffers(filter, f.id)) << f.id;
    EXPECT_TRUE(comboOffers(robustness_.filterField(), f.id)) << f.id;
    EXPECT_EQ(tipFilterKind(f.id), f.kind);
    EXPECT_EQ(sessionWith({"--set", std::string("filter=") + f.id}).controller.filter, f.id);
  }
  const Scene scene = loadPhantom(cli::defaultPhantom()).scene;
  ASSERT_FALSE(scene.tissue.layers.empty());
  for (const VariationKind& v : variationKinds()) {
    EXPECT_NE(study_help_.find(std::string(v.syntax) + ": " + v.summary), std::string::npos) << v.syntax;
    QCheckBox* box = robustness_.variationField()->checkBox(QString(v.syntax));
    ASSERT_NE(box, nullptr) << v.syntax;
    EXPECT_TRUE(box->toolTip().contains(QString(v.summary))) << v.syntax;
    const std::string item = std::string(v.id) + ":" +
                             (v.per_layer ? scene.tissue.layers.front().name + ":" : "") + "0.1";
    const VariationSpec spec = parseVariation(item, scene);
    ASSERT_EQ(spec.terms.size(), 1u) << item;
    EXPECT_EQ(spec.terms[0].kind, v.kind) << item;
    EXPECT_EQ(spec.terms[0].amount, 0.1);
  }
}

}  // namespace
}  // namespace needlelab
