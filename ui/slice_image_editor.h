#pragma once

#include <QObject>
#include <QPointF>
#include <QString>
#include <memory>
#include <optional>

#include "phantom/phantom.h"

class QSlider;
class QWidget;

namespace needlelab::ui {

class Dialogs;
class Document;
class SliceView;

/// The slice image under the plan (PNG, JPEG, DICOM): importing it, its scale from two
/// points of known distance, its place and its opacity. Each change is one undoable edit of
/// the document.
class SliceImageEditor : public QObject {
  Q_OBJECT

 public:
  SliceImageEditor(Document& doc, SliceView& view, QWidget* window, const std::unique_ptr<Dialogs>& dialogs);

  /// The image's opacity slider (for the status bar; enabled when there is an image).
  [[nodiscard]] QSlider* makeOpacitySlider();
  /// False with the reason if the file cannot be read (the plan is kept).
  bool importSliceImage(const QString& file, QString* error);
  /// The two points' true distance is asked; the first point keeps its place.
  void setImageScale(QPointF first_mm, QPointF second_mm);
  void moveImage(double dx_mm, double dy_mm);
  void setImageOpacity(double opacity);
  void removeImage();
  /// File → Import slice image: through the dialogs.
  void importInteractive();

 signals:
  void message(const QString& text);

 private:
  bool editBackground(const std::optional<BackgroundImage>& background, const QString& what,
                      QString* error = nullptr);
  void showImageState();

  Document& doc_;
  SliceView& view_;
  QWidget* window_;
  const std::unique_ptr<Dialogs>& dialogs_;
  QSlider* opacity_ = nullptr;
};

}  // namespace needlelab::ui
