#pragma once

#include <QSize>
#include <QString>

class QWidget;

namespace needlelab::ui {

/// The file name as the user meant it: if it has no suffix of the chosen filter (e.g.
/// "plan1" with "NeedleLab session (*.nlsession)"), the filter's first suffix is added, so
/// that the file shows in the Open dialog and its format is known. A suffix typed that one
/// of `offered` (all the dialog's filters, ";;"-separated) names wins over the chosen
/// filter: "charts.pdf" with the PNG filter chosen stays a PDF.
[[nodiscard]] QString withFilterSuffix(const QString& file, const QString& selected_filter,
                                       const QString& offered = {});

struct FigureOptions;

/// The questions the window asks. The window asks them through this interface, so that GUI
/// tests can answer them (the default shows Qt's dialogs).
class Dialogs {
 public:
  virtual ~Dialogs() = default;
  /// A file to open, or empty.
  virtual QString openFile(QWidget* parent, const QString& title, const QString& filters);
  /// A file to write and the filter chosen (filters separated by ";;"), or empty.
  virtual QString pickSaveFile(QWidget* parent, const QString& title, const QString& suggested,
                               const QString& filters, QString* selected_filter);
  enum class Answer { kSave, kDiscard, kCancel };
  /// "Save changes to …?" before the work would be replaced or lost.
  virtual Answer askToSave(QWidget* parent, const QString& question);
  /// A yes/no question (replace existing files?).
  virtual bool confirm(QWidget* parent, const QString& title, const QString& question);
  virtual void warn(QWidget* parent, const QString& title, const QString& text);
  /// Information to read (About, keyboard shortcuts); rich text allowed.
  virtual void inform(QWidget* parent, const QString& title, const QString& text);
  /// A figure's size (mm or px), DPI, type size, legend and background for an export
  /// (`options` holds the suggestion and receives the answer), or false if cancelled.
  virtual bool chooseFigure(QWidget* parent, const QString& title, FigureOptions* options);
  /// An image size in pixels for an export, or an empty size if cancelled.
  virtual QSize chooseSize(QWidget* parent, const QString& title, QSize suggested);
  /// A number (a distance in mm), or false if cancelled.
  virtual bool askNumber(QWidget* parent, const QString& title, const QString& label, double suggested,
                         double min, double max, double* value);

  /// pickSaveFile with the chosen filter's suffix added where missing; when that names an
  /// existing file, confirm() asks before it is chosen (empty if declined).
  QString saveFile(QWidget* parent, const QString& title, const QString& suggested,
                   const QString& filters);
};

}  // namespace needlelab::ui
