// The window in German (issue 23, "Translatable, as Qt applications are"): the translator the
// application installs (ui/gui_main.h installTranslations) turns menus, docks and tabs German
// and makes the numbers it shows use the decimal comma; in English they are the source strings.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QMenuBar>
#include <QTabWidget>
#include <QTableWidget>

#include "control/registry.h"
#include "control/sensor.h"
#include "control/settings.h"
#include "control/target_sensor.h"
#include "core_words.h"
#include "document.h"
#include "field_words.h"
#include "gui_main.h"
#include "io/phantom_file.h"
#include "main_window.h"
#include "panels/controller_panel.h"
#include "panels/phantom_editor.h"
#include "panels/pick_list.h"
#include "panels/robustness_panel.h"
#include "panels/study_panel.h"
#include "panels/targets_panel.h"
#include "phantom/plan_safety.h"
#include "refusal_words.h"
#include "session_controller.h"
#include "sim/scene.h"
#include "study/variation.h"
#include "slice_view.h"
#include "words.h"

namespace needlelab::ui {
namespace {

/// Restores the language the other tests expect (the source strings, C numbers) when a test ends.
class TranslationTest : public ::testing::Test {
 protected:
  void TearDown() override {
    qunsetenv("NEEDLELAB_LANG");
    installTranslations("C");
    QLocale::setDefault(saved_);
  }
  const QLocale saved_;
};

/// What the test reads off a window: titles and shown numbers.
struct Shown {
  QString file_menu, run_menu, targets_dock, charts_dock, tip_tab, mouse, depth_cell;
  /// Words of the core's registries: the controller dock's label of the lateral step bound
  /// and its tooltip, a controller kind in its combo box, the phantom editor's row of the
  /// needle length and its layer table's column of the layer's start.
  QString bound_label, bound_tooltip, kind_item, needle_row, layer_start;
};

Shown showWindow() {
  MainWindow w;
  QString err;
  EXPECT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
  Shown s;
  const QList<QAction*> menus = w.menuBar()->actions();
  EXPECT_GE(menus.size(), 4);
  if (menus.size() >= 4) {
    s.file_menu = menus[0]->text();
    s.run_menu = menus[3]->text();
  }
  s.targets_dock = w.findChild<QDockWidget*>("targets")->windowTitle();
  s.charts_dock = w.findChild<QDockWidget*>("charts")->windowTitle();
  s.tip_tab = w.chartTabs()->tabText(0);
  emit w.sliceView()->mouseMovedMm(12.5, -3.25);
  s.mouse = w.findChild<QLabel*>("mouse_position")->text();
  const QTableWidget* targets = w.findChild<TargetsPanel*>()->table();
  EXPECT_GE(targets->rowCount(), 1);
  if (targets->rowCount() >= 1) s.depth_cell = targets->item(0, 2)->text();
  const auto* controller = w.findChild<ControllerPanel*>();
  const auto* bound = controller->findChild<QLabel*>("label_regulation_bound_mm");
  EXPECT_NE(bound, nullptr);
  if (bound) {
    s.bound_label = bound->text();
    s.bound_tooltip = bound->toolTip();
  }
  const QList<QComboBox*> kinds = controller->findChildren<QComboBox*>();
  for (const QComboBox* combo : kinds) {
    const int mech = combo->findData(QString("mech"));
    if (mech >= 0) s.kind_item = combo->itemText(mech);
  }
  const auto* phantom = w.findChild<PhantomEditor*>();
  const QTableWidget* params = phantom->parameterTable();
  EXPECT_GE(params->rowCount(), 1);
  if (params->rowCount() >= 1) s.needle_row = params->verticalHeaderItem(0)->text();
  EXPECT_GE(phantom->layerTable()->columnCount(), 2);
  if (phantom->layerTable()->columnCount() >= 2) s.layer_start = phantom->layerTable()->horizontalHeaderItem(1)->text();
  return s;
}

TEST_F(TranslationTest, GermanTurnsMenusDocksAndTabsGermanAndNumbersGetTheDecimalComma) {
  EXPECT_EQ(installTranslations("de"), "de_DE");
  const Shown de = showWindow();
  EXPECT_EQ(de.file_menu, "&Datei");
  EXPECT_EQ(de.run_menu, "&Lauf");
  EXPECT_EQ(de.targets_dock, "Ziele");
  EXPECT_EQ(de.charts_dock, "Diagramme");
  EXPECT_EQ(de.tip_tab, "Spitze");
  EXPECT_EQ(de.mouse, "x 12,50 mm, y -3,25 mm");
  EXPECT_EQ(de.depth_cell, "30,62");  // prostate.json's target 1 at depth 30.62 mm
  // The core's registry words (ui/core_words.h), German too.
  EXPECT_EQ(de.bound_label.toStdString(), "Seitliche Schrittgrenze [mm]");
  EXPECT_TRUE(de.bound_tooltip.startsWith("Größtes |Δy_base| oder |Δy_template| je Schritt")) << de.bound_tooltip.toStdString();
  EXPECT_EQ(de.kind_item.toStdString(), "mechanikbasiert (zentrale Differenzen)");
  EXPECT_EQ(de.needle_row.toStdString(), "Nadellänge [mm]");
  EXPECT_EQ(de.layer_start.toStdString(), "Beginn [mm]");
}

TEST_F(TranslationTest, EnglishAndCShowTheSourceStringsAndTheDecimalPoint) {
  for (const QString lang : {"en", "C"}) {
    SCOPED_TRACE(lang.toStdString());
    installTranslations("de");  // and back: the German translator goes
    installTranslations(lang);
    const Shown en = showWindow();
    EXPECT_EQ(en.file_menu, "&File");
    EXPECT_EQ(en.run_menu, "&Run");
    EXPECT_EQ(en.targets_dock, "Targets");
    EXPECT_EQ(en.charts_dock, "Charts");
    EXPECT_EQ(en.tip_tab, "Tip");
    EXPECT_EQ(en.mouse, "x 12.50 mm, y -3.25 mm");
    EXPECT_EQ(en.depth_cell, "30.62");
    EXPECT_EQ(en.bound_label.toStdString(), "Lateral step bound [mm]");
    EXPECT_TRUE(en.bound_tooltip.startsWith("Largest |Δy_base| or |Δy_template| per step")) << en.bound_tooltip.toStdString();
    EXPECT_EQ(en.kind_item.toStdString(), "mechanics-based (central differences)");
    EXPECT_EQ(en.needle_row.toStdString(), "needle length [mm]");
    EXPECT_EQ(en.layer_start.toStdString(), "start [mm]");
  }
}

TEST_F(TranslationTest, ARefusalNamesTheFieldByItsLabelInTheWindowsLanguage) {
  const std::string refusal = "controller.horizon_mm: 300 is outside [0.001, 200] mm";
  installTranslations("de");
  EXPECT_EQ(refusalInWords(refusal).toStdString(), "Vorhersagehorizont muss ≤ 200 mm sein (eingegeben: 300 mm)");
  EXPECT_EQ(refusalInWords("controller.min_stretch: 1.5 is outside [0, 0.99]").toStdString(),
            "Mindestdehnung muss ≤ 0,99 sein (eingegeben: 1,5)");
  EXPECT_EQ(notANumberInWords("needle.length_mm", "abc").toStdString(), "Nadellänge muss eine Zahl sein (eingegeben: „abc“)");
  installTranslations("C");
  EXPECT_EQ(refusalInWords(refusal).toStdString(), "Prediction horizon must be ≤ 200 mm (got 300 mm)");
  EXPECT_EQ(refusalInWords("controller.min_stretch: 1.5 is outside [0, 0.99]").toStdString(),
            "Minimum stretch must be ≤ 0.99 (got 1.5)");
}

// The validators' other reasons (core/refusal_words.h), as the real validators give them: in
// German from their patterns, in English as before; files and the command line keep English.
TEST_F(TranslationTest, TheValidatorsOtherReasonsSpeakTheWindowsLanguage) {
  const Phantom prostate = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  Phantom thin = prostate;
  thin.scene.tissue.layers[4].x_end_mm = thin.scene.tissue.layers[4].x_start_mm;
  const std::string no_thickness = validateScene(thin.scene);
  Phantom deep = prostate;
  deep.targets[0].depth_mm = 500.0;
  const std::string outside = validateTargets(deep.scene, deep.targets);
  Scene wide = prostate.scene;
  wide.needle.inner_diameter_mm = 2.0;
  const std::string hollow = validateScene(wide);
  ControllerSettings data = controllerByName("data");
  data.min_stretch = 0.9;
  const std::string needs_model = validateControllerSettings(data);
  ControllerSettings noisy = controllerByName("data");
  noisy.sensor = "gaussian:-1";
  const std::string bad_sensor = validateControllerSettings(noisy);
  Phantom soft = prostate;
  soft.scene.tissue.layers[4].mu_pa = 2e7;
  const std::string too_stiff = validateScene(soft.scene);
  // The core's words stay English (files, command line).
  EXPECT_EQ(no_thickness, "layers[4].x_end_mm: must be greater than x_start_mm (zero or negative thickness) (layer 'prostate')");
  EXPECT_EQ(bad_sensor, "controller.sensor: sensor 'gaussian:-1': S must be > 0 mm");

  installTranslations("de");
  EXPECT_EQ(refusalInWords(no_thickness, &thin).toStdString(),
            "prostate: Ende muss größer als Beginn sein (Dicke null oder negativ)");
  EXPECT_EQ(refusalInWords(outside, &deep).toStdString(),
            "Ziel " + std::to_string(deep.targets[0].id) +
                ": x 500 mm liegt außerhalb des Gewebes (das Gewebe reicht von 0 bis 75,5 mm)");
  EXPECT_EQ(refusalInWords(hollow).toStdString(),
            "Innendurchmesser muss ≥ 0 und kleiner als Außendurchmesser sein (eingegeben: 2)");
  EXPECT_EQ(refusalInWords(needs_model).toStdString(),
            "Mindestdehnung braucht einen mechanikbasierten Regler (sein Modell sagt die "
            "Gewebedehnung vorher); „data“ hat keines");
  EXPECT_EQ(refusalInWords(bad_sensor).toStdString(), "Sensor: Sensor „gaussian:-1“: S muss > 0 mm sein");
  EXPECT_EQ(refusalInWords(too_stiff, &soft).toStdString(),
            "prostate: μ muss ≤ 1e7 Pa sein (eingegeben: 2e7 Pa; Weichgewebe und Gele: 0 bis 10 MPa)");
  {
    // The phantom editor says it beside the table: the prostate's end typed onto its start.
    MainWindow w;
    QString err;
    ASSERT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
    QTableWidget* layers = w.layerTable();
    ASSERT_EQ(layers->item(4, 0)->text(), "prostate");
    layers->item(4, 2)->setText(layers->item(4, 1)->text());
    EXPECT_EQ(w.findChild<PhantomEditor*>()->layerRefusalText().toStdString(),
              "✖ prostate: Ende muss größer als Beginn sein (Dicke null oder negativ)");
    EXPECT_EQ(w.phantom().scene.tissue.layers[4].x_end_mm, prostate.scene.tissue.layers[4].x_end_mm);
  }
  // Nested reasons, empty values and typed text that looks like a pattern or a number.
  EXPECT_EQ(reasonInWords(validateSensorSpec("gaussian:abc")).toStdString(),
            "Sensor „gaussian:abc“: S „abc“ ist keine endliche Dezimalzahl");
  EXPECT_EQ(reasonInWords(validateSensorSpec("gaussian:")).toStdString(),
            "Sensor „gaussian:“: S „“ ist keine endliche Dezimalzahl");
  EXPECT_EQ(reasonInWords(validateSensorSpec("gaussian:0.50:-1")).toStdString(),
            "Sensor „gaussian:0.50:-1“: K muss ≥ 0 sein");
  EXPECT_EQ(reasonInWords(validateTargetSensorSpec("ultrasound:x")).toStdString(),
            "Zielsensor „ultrasound:x“: S „x“ ist keine endliche Dezimalzahl");
  EXPECT_EQ(controllerNameProblem("empty").left(26).toStdString(), "unbekannter Regler „empty“");
  try {
    (void)parseVariation("mu:prostate:", prostate.scene);
    ADD_FAILURE() << "an empty coefficient of variation was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(reasonInWords(e.what()).toStdString(),
              "„mu:prostate:“: der Variationskoeffizient „“ muss eine endliche Dezimalzahl ≥ 0 sein");
  }
  installTranslations("C");
  EXPECT_EQ(refusalInWords(no_thickness, &thin).toStdString(),
            "prostate: end must be greater than start (zero or negative thickness)");
  EXPECT_EQ(refusalInWords(outside, &deep).toStdString(),
            "target " + std::to_string(deep.targets[0].id) +
                ": x 500 mm lies outside the tissue (tissue spans 0 to 75.5 mm)");
  EXPECT_EQ(refusalInWords(bad_sensor).toStdString(), "Sensor: sensor 'gaussian:-1': S must be > 0 mm");
}

// A campaign's refused variation and sensor, beside their pick lists, in German.
TEST_F(TranslationTest, TheRobustnessTabSaysARefusedVariationAndSensorInGerman) {
  installTranslations("de");
  MainWindow w;
  QString err;
  ASSERT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
  RobustnessPanel* lab = w.robustnessPanel();
  lab->targetsField()->setText("9");
  lab->controllersField()->setText("mech-50");
  lab->variationField()->setText("mu:prostate:-1");
  EXPECT_FALSE(lab->start());
  EXPECT_EQ(lab->variationField()->problem().toStdString(),
            "„mu:prostate:-1“: der Variationskoeffizient „-1“ muss eine endliche Dezimalzahl ≥ 0 sein");
  EXPECT_TRUE(w.lastMessage().contains("der Variationskoeffizient")) << w.lastMessage().toStdString();
  lab->variationField()->setText("mu:0.3");
  lab->sensorField()->setText("gaussian:-1");
  EXPECT_FALSE(lab->start());
  EXPECT_EQ(lab->sensorField()->problem().toStdString(), "Sensor „gaussian:-1“: S muss > 0 mm sein");
}

// A controller the Study tab's list names with a parameter out of range, and one no kind
// takes, in German beside the list.
TEST_F(TranslationTest, TheStudyTabSaysARefusedControllerInGerman) {
  installTranslations("de");
  MainWindow w;
  QString err;
  ASSERT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
  StudyPanel* study = w.studyPanel();
  study->setChoice("9", false, true, "mech*5000");
  study->start();
  EXPECT_FALSE(study->running());
  EXPECT_EQ(study->controllersField()->problem().toStdString(),
            "mech*5000: Modulfaktor des Modells muss ≤ 1000 × sein (eingegeben: 5000 ×)");
  EXPECT_EQ(controllerNameProblem("mech-5O").left(28).toStdString(), "unbekannter Regler „mech-5O“");
  EXPECT_TRUE(controllerNameProblem("mech*0.5").isEmpty());
}

// Every refusal pattern has its German, and the window finds it, and no other, in a reason
// made from it: with values that are neither numbers nor keys, the reason comes out as the
// pattern's German with those values in their places.
TEST_F(TranslationTest, EveryRefusalPatternIsFoundAndSaidInGerman) {
  installTranslations("de");
  const std::vector<const char*> patterns = refusalWords();
  ASSERT_GE(patterns.size(), 40u);
  for (const char* p : patterns) {
    SCOPED_TRACE(p);
    EXPECT_NE(coreWord(p).toStdString(), p) << "no German for this pattern";
    const std::string english = Words{}.say(p, {"«a»", "«b»", "«c»", "«d»", "«e»"});
    // Found as this very pattern: its German with the same values in their places.
    QString expected = QString::fromStdString(windowWords().say(p, {"«a»", "«b»", "«c»", "«d»", "«e»"}));
    expected.replace(">=", "≥").replace("<=", "≤");
    EXPECT_EQ(reasonInWords(english).toStdString(), expected.toStdString());
    const std::string german = refusalInWords("controller.sensor: " + english).toStdString();
    EXPECT_EQ(german.find(english), std::string::npos) << german;
  }
}

// The core's sentences (core/words.h) in the window's words and numbers: run and controller
// names (legends, kept runs, the report's header), stop reasons, plan warnings; English and
// C numbers for the command line and files.
TEST_F(TranslationTest, RunNamesStopReasonsAndPlanWarningsSpeakTheWindowsLanguage) {
  ControllerSettings exact = controllerByName("mech*1.2345-exact");
  exact.min_stretch = 0.95;
  const OrganProximity near{"urethra", 9.84, 35.0, 52.04, 0, 0};
  TargetWarning outside;
  outside.outside_biopsy_organ = true;
  outside.near.organ = "prostate";
  outside.near.distance_mm = 3.14;
  installTranslations("de");
  EXPECT_EQ(runDisplayName(9, Task::kPointStabilization, controllerByName("mech-50"), windowWords()),
            "Ziel 9 · Punkt · Mechanik −50 %");
  EXPECT_EQ(controllerDisplayName(exact, windowWords()), "Mechanik ×1,2345, linearisiertes J, λ ≥ 0,95");
  EXPECT_EQ(coreWord(stopReasonText(StopReason::kStepLimit)).toStdString(), "Schrittgrenze erreicht");
  EXPECT_EQ(proximityText(near, windowWords()), "führt 9,8 mm an urethra vorbei (x 35,0–52,0 mm)");
  EXPECT_EQ(warningText(outside, windowWords()), "außerhalb von prostate (dem Biopsieorgan), 3,1 mm davon entfernt");
  // The files' words stay English whatever the window speaks.
  EXPECT_EQ(runDisplayName(9, Task::kPointStabilization, controllerByName("mech-50")), "target 9 · point · mechanics −50 %");
  installTranslations("C");
  EXPECT_EQ(runDisplayName(9, Task::kPathFollowing, controllerByName("mech-50"), windowWords()),
            "target 9 · path · mechanics −50 %");
  EXPECT_EQ(controllerDisplayName(exact, windowWords()), "mechanics ×1.2345, linearised J, λ ≥ 0.95");
  EXPECT_EQ(coreWord(stopReasonText(StopReason::kStepLimit)).toStdString(), "step limit reached");
  EXPECT_EQ(proximityText(near, windowWords()), "passes 9.8 mm from urethra (x 35.0–52.0 mm)");
  EXPECT_EQ(warningText(outside), "outside the prostate (the biopsy organ), 3.1 mm from it");
}

// The editors show and read numbers the window's way: "0,5" in German, and "0.5" (as files
// write it) is still understood; C stays as it was.
TEST_F(TranslationTest, EditorsShowAndTakeTheDecimalCommaInGerman) {
  installTranslations("de");
  MainWindow w;
  QString err;
  ASSERT_TRUE(w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) << err.toStdString();
  auto* bound = qobject_cast<QLineEdit*>(w.controllerPanel()->fieldEditor("regulation_bound_mm"));
  ASSERT_NE(bound, nullptr);
  EXPECT_EQ(bound->text(), "0,5");
  bound->setText("0,75");
  emit bound->editingFinished();
  EXPECT_DOUBLE_EQ(w.document().controller().regulation_bound_mm, 0.75);
  EXPECT_EQ(bound->text(), "0,75");
  bound->setText("0.6");
  emit bound->editingFinished();
  EXPECT_DOUBLE_EQ(w.document().controller().regulation_bound_mm, 0.6);
  bound->setText("1.000");  // a group separator is not taken as one: 1.0, not 1000 (refused)
  emit bound->editingFinished();
  EXPECT_DOUBLE_EQ(w.document().controller().regulation_bound_mm, 1.0);
  // The layer table: prostate μ typed with a comma.
  QTableWidget* layers = w.layerTable();
  ASSERT_EQ(layers->item(4, 0)->text(), "prostate");
  layers->item(4, 3)->setText("1600,5");
  EXPECT_DOUBLE_EQ(w.phantom().scene.tissue.layers[4].mu_pa, 1600.5);
  EXPECT_EQ(layers->item(4, 3)->text(), "1600,5");
  EXPECT_EQ(typedNumber("nan"), std::nullopt);
  EXPECT_EQ(typedNumber("1,5e3"), 1500.0);
  installTranslations("C");
  EXPECT_EQ(typedNumber("1,5"), std::nullopt);
  EXPECT_EQ(typedNumber("1.5"), 1.5);
  EXPECT_EQ(editableNumber(10000.5, 12), "10000.5");
}

TEST_F(TranslationTest, TheEnvironmentPicksTheLanguageWhenNoneIsGiven) {
  qputenv("NEEDLELAB_LANG", "de");
  EXPECT_EQ(installTranslations(), "de_DE");
  EXPECT_EQ(showWindow().targets_dock, "Ziele");
  // Qt's own words too, where Debian ships them (qt6-translations-l10n).
  EXPECT_EQ(QCoreApplication::translate("QPlatformTheme", "Cancel"), "Abbrechen");
}

}  // namespace
}  // namespace needlelab::ui
