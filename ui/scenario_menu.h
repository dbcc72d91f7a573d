#pragma once

#include <QString>
#include <functional>
#include <vector>

class QMenu;

namespace needlelab::ui {

/// A scenario phantom (phantoms/scenarios/*.json): its file, name and description.
struct ScenarioEntry {
  QString file;
  QString name;
  QString description;
};

/// The scenario phantoms of `directory` that load, sorted by file name.
[[nodiscard]] std::vector<ScenarioEntry> listScenarios(const QString& directory);

/// Where the scenarios beside a phantom file are: its directory's "scenarios" folder if there
/// is one (the bundled prostate.json's), its own directory if that is a "scenarios" folder
/// (a scenario's), else empty.
[[nodiscard]] QString scenarioDirectoryFor(const QString& phantom_file);

/// File → Open scenario: a submenu (object name "open_scenario") listed afresh from
/// directory() each time it opens, one action per scenario ("drift-lateral — <name>", the
/// description as tooltip and status tip, object name "scenario:<stem>"); choosing one calls
/// open(file). Without scenarios it holds one disabled "(no scenarios found)".
QMenu* addScenarioMenu(QMenu* file, std::function<QString()> directory,
                       std::function<void(const QString&)> open);

}  // namespace needlelab::ui
