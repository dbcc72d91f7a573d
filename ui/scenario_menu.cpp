#include "scenario_menu.h"

#include <QAction>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QMenu>

#include "io/phantom_file.h"

namespace needlelab::ui {

std::vector<ScenarioEntry> listScenarios(const QString& directory) {
  std::vector<ScenarioEntry> out;
  if (directory.isEmpty()) return out;
  const QFileInfoList files = QDir(directory).entryInfoList({"*.json"}, QDir::Files, QDir::Name);
  for (const QFileInfo& f : files) {
    try {
      const Phantom p = loadPhantom(f.absoluteFilePath().toStdString());
      out.push_back({f.absoluteFilePath(), QString::fromStdString(p.name), QString::fromStdString(p.description)});
    } catch (const std::exception&) {
      // Not a phantom this NeedleLab opens: not a scenario to offer.
    }
  }
  return out;
}

QString scenarioDirectoryFor(const QString& phantom_file) {
  const QDir dir = QFileInfo(phantom_file).absoluteDir();
  if (QFileInfo(dir.filePath("scenarios")).isDir()) return dir.filePath("scenarios");
  if (dir.dirName() == "scenarios") return dir.absolutePath();
  return {};
}

QMenu* addScenarioMenu(QMenu* file, std::function<QString()> directory,
                       std::function<void(const QString&)> open) {
  QMenu* menu = file->addMenu(QCoreApplication::translate("ScenarioMenu", "Open &scenario"));
  menu->setObjectName("open_scenario");
  menu->setToolTipsVisible(true);
  auto fill = [menu, directory, open] {
    menu->clear();
    const std::vector<ScenarioEntry> scenarios = listScenarios(directory());
    for (const ScenarioEntry& s : scenarios) {
      const QString stem = QFileInfo(s.file).completeBaseName();
      QAction* a = menu->addAction(stem + " — " + s.name);
      a->setObjectName("scenario:" + stem);
      a->setToolTip(s.description);
      a->setStatusTip(s.description);
      const QString f = s.file;
      QObject::connect(a, &QAction::triggered, menu, [open, f] { open(f); });
    }
    if (scenarios.empty()) menu->addAction(QCoreApplication::translate("ScenarioMenu", "(no scenarios found)"))->setEnabled(false);
  };
  QObject::connect(menu, &QMenu::aboutToShow, menu, fill);
  fill();
  return menu;
}

}  // namespace needlelab::ui
