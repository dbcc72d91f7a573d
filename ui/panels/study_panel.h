#pragma once

#include <QStringList>
#include <QWidget>
#include <vector>

#include "study/study.h"

class QCheckBox;
class QComboBox;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace needlelab::ui {

class BackgroundJob;
class Document;
class PickList;

/// The study of the document's biopsy targets: the targets, tasks and controllers chosen
/// (every target and the paper's four controllers by default), run in the background with
/// progress and cancel; its table of efforts P per target and controller; a click on a row
/// shows that target's runs.
class StudyPanel : public QWidget {
  Q_OBJECT

 public:
  explicit StudyPanel(Document* doc, QWidget* parent = nullptr);
  ~StudyPanel() override;

  void start();
  void cancel();
  /// What start() runs: the choice of targets, tasks and controllers. Throws
  /// std::invalid_argument naming the field and the bad item.
  [[nodiscard]] StudySpec spec() const;
  /// Sets the choice: target ids ("" for all), tasks, controller names (comma-separated).
  void setChoice(const QString& targets, bool path, bool point, const QString& controllers);
  [[nodiscard]] bool running() const;
  [[nodiscard]] const std::vector<RunResult>& results() const { return results_; }
  [[nodiscard]] QTableWidget* table() const { return table_; }
  /// The controllers' pick list (the registry's names, checked).
  [[nodiscard]] PickList* controllersField() const { return controllers_; }
  [[nodiscard]] BackgroundJob& job() const { return *job_; }

 signals:
  /// The runs of one target and task, to chart: a row was clicked or selected. `chosen` is
  /// the index in `runs` of the run whose cell was clicked (a controller's column), or -1
  /// (the target's own columns).
  void runsSelected(const std::vector<needlelab::RunResult>& runs, const QString& what, int chosen);
  void message(const QString& text);

 private:
  void fill();
  void resultsChanged();
  /// The table's rows of these runs, as the session keeps them.
  [[nodiscard]] static std::vector<StudyResultRow> rowsOf(const std::vector<RunResult>& results);
  void showRow(int row, int column);
  [[nodiscard]] Task shownTask() const;
  /// What spec() says when no controller is chosen.
  [[nodiscard]] static QString controllersProblem();

  Document* doc_;
  BackgroundJob* job_ = nullptr;
  QPushButton *start_ = nullptr, *cancel_ = nullptr;
  QComboBox* task_ = nullptr;
  QLineEdit* targets_ = nullptr;
  PickList* controllers_ = nullptr;
  QCheckBox *path_ = nullptr, *point_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QTableWidget* table_ = nullptr;
  std::vector<RunResult> results_;
  QStringList columns_;  ///< The table's controller columns' names, from the fourth column on.
  bool filling_ = false;  ///< fill() is refilling the table (its current cell moves, nobody chose it).
};

}  // namespace needlelab::ui
