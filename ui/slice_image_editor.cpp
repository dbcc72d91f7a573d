#include "slice_image_editor.h"

#include <QFileInfo>
#include <QLocale>
#include <QSignalBlocker>
#include <QSlider>
#include <algorithm>
#include <array>
#include <cmath>

#include "dialogs.h"
#include "document.h"
#include "slice_image.h"
#include "slice_view.h"

namespace needlelab::ui {

SliceImageEditor::SliceImageEditor(Document& doc, SliceView& view, QWidget* window,
                                   const std::unique_ptr<Dialogs>& dialogs)
    : doc_(doc), view_(view), window_(window), dialogs_(dialogs) {
  connect(&view_, &SliceView::scalePointsPicked, this, [this](QPointF a, QPointF b) { setImageScale(a, b); });
  connect(&view_, &SliceView::imageMoveRequested, this, [this](double dx, double dy) { moveImage(dx, dy); });
}

QSlider* SliceImageEditor::makeOpacitySlider() {
  // One undoable edit per change (not one per pixel of a drag).
  opacity_ = new QSlider(Qt::Horizontal);
  opacity_->setObjectName("image_opacity");
  opacity_->setRange(0, 100);
  opacity_->setFixedWidth(90);
  opacity_->setToolTip(tr("Opacity of the slice image under the plan (File → Import slice image…)"));
  auto set_opacity = [this] {
    if (!opacity_->isSliderDown()) setImageOpacity(opacity_->value() / 100.0);
  };
  connect(opacity_, &QSlider::valueChanged, this, set_opacity);
  connect(opacity_, &QSlider::sliderReleased, this, set_opacity);
  connect(&doc_, &Document::phantomChanged, this, [this] { showImageState(); });
  showImageState();
  return opacity_;
}

void SliceImageEditor::importInteractive() {
  const QString f = dialogs_->openFile(window_, tr("Import slice image"),
                                       tr("Slice images (*.png *.jpg *.jpeg *.dcm *.dicom);;All files (*)"));
  if (f.isEmpty()) return;
  QString err;
  if (!importSliceImage(f, &err) && !err.isEmpty()) dialogs_->warn(window_, tr("Import slice image"), err);
}

void SliceImageEditor::removeImage() {
  if (doc_.phantom().background) editBackground(std::nullopt, tr("remove slice image"));
}

bool SliceImageEditor::editBackground(const std::optional<BackgroundImage>& background, const QString& what,
                                      QString* error) {
  Phantom p = doc_.phantom();
  if (p.background == background) return true;
  p.background = background;
  QString why;
  const bool ok = doc_.editPhantom(p, what, Document::kKeepSelection, &why);
  if (!ok) {
    emit message(why);
    if (error) *error = why;
  }
  return ok;
}

bool SliceImageEditor::importSliceImage(const QString& file, QString* error) {
  LoadedSliceImage loaded;
  if (!loadSliceImage(file, loaded, error)) return false;  // the plan stays as it is
  BackgroundImage b;
  b.file = QFileInfo(file).absoluteFilePath().toStdString();
  // A multi-frame file (an ultrasound cine loop): the frame to show, the first by default.
  if (loaded.frames > 1) {
    double chosen = 0.0;
    if (!dialogs_->askNumber(window_, tr("Import slice image"),
                             tr("%1 has %2 frames. The frame to show (from 0):")
                                 .arg(QFileInfo(file).fileName() + (loaded.frames > 1 ? tr(", frame %1").arg(b.frame) : QString()))
                                 .arg(loaded.frames),
                             0.0, 0.0, loaded.frames - 1.0, &chosen)) {
      if (error) error->clear();  // cancelled: nothing to warn of
      return false;
    }
    b.frame = static_cast<int>(std::lround(chosen));
    if (b.frame != 0 && !loadSliceImage(file, loaded, error, b.frame)) return false;
  }
  const std::vector<Layer>& layers = doc_.phantom().scene.tissue.layers;
  std::array<double, 2> sp{};
  if (loaded.dicom_has_spacing) {
    b.has_spacing = false;  // the file's own
    sp = loaded.dicom_spacing_mm;
  } else {
    // A first guess until Tools → Set slice image scale: the image as wide as the tissue.
    b.has_spacing = true;
    const double depth = layers.empty() ? 100.0 : layers.back().x_end_mm;
    const double s = std::clamp(depth / loaded.image.width(), 1e-4, 100.0);
    b.pixel_spacing_mm = {s, s};
    sp = b.pixel_spacing_mm;
  }
  // The left edge at the skin, centred on the insertion axis.
  b.origin_mm = {0.5 * sp[0], 0.5 * (loaded.image.height() - 1) * sp[1]};
  if (!editBackground(b, tr("import slice image"), error)) return false;
  emit message(tr("slice image %1 (%2 × %3 px, %4 mm per pixel%5)")
                 .arg(QFileInfo(file).fileName())
                 .arg(loaded.image.width())
                 .arg(loaded.image.height())
                 .arg(QLocale().toString(sp[0], 'g', 4))
                 .arg(loaded.dicom_has_spacing ? tr(", from the DICOM") : tr("; set its scale with Tools → Set slice image scale")));
  return true;
}

void SliceImageEditor::setImageScale(QPointF a_mm, QPointF b_mm) {
  if (!doc_.phantom().background) return;
  BackgroundImage b = *doc_.phantom().background;
  const std::array<double, 2> sp = effectiveSpacing(b, view_.backgroundImage());
  const double measured = std::hypot(b_mm.x() - a_mm.x(), b_mm.y() - a_mm.y());
  if (!(measured > 0.0)) {
    emit message(tr("the two points are the same: no scale"));
    return;
  }
  double typed = 0.0;
  if (!dialogs_->askNumber(window_, tr("Set slice image scale"),
                           tr("The two points are %1 mm apart at the image's present scale. "
                              "Their true distance (mm):").arg(QLocale().toString(measured, 'f', 2)),
                           measured, 1e-3, 1e4, &typed)) {
    return;
  }
  const double f = typed / measured;
  // The first point keeps its place: its pixel coordinates, at the new spacing.
  const double i = (a_mm.x() - b.origin_mm[0]) / sp[0], j = (b.origin_mm[1] - a_mm.y()) / sp[1];
  b.has_spacing = true;
  b.pixel_spacing_mm = {sp[0] * f, sp[1] * f};
  b.origin_mm = {a_mm.x() - i * b.pixel_spacing_mm[0], a_mm.y() + j * b.pixel_spacing_mm[1]};
  if (editBackground(b, tr("set slice image scale"))) {
    emit message(tr("slice image: %1 mm per pixel").arg(QLocale().toString(b.pixel_spacing_mm[0], 'g', 4)));
  }
}

void SliceImageEditor::moveImage(double dx_mm, double dy_mm) {
  if (!doc_.phantom().background) return;
  BackgroundImage b = *doc_.phantom().background;
  b.origin_mm = {b.origin_mm[0] + dx_mm, b.origin_mm[1] + dy_mm};
  editBackground(b, tr("move slice image"));
}

void SliceImageEditor::setImageOpacity(double opacity) {
  if (!doc_.phantom().background) return;
  BackgroundImage b = *doc_.phantom().background;
  b.opacity = std::clamp(opacity, 0.0, 1.0);
  editBackground(b, tr("slice image opacity"));
}

void SliceImageEditor::showImageState() {
  const std::optional<BackgroundImage>& b = doc_.phantom().background;
  opacity_->setEnabled(b.has_value());
  if (b) {
    const QSignalBlocker block(opacity_);
    opacity_->setValue(static_cast<int>(std::lround(b->opacity * 100.0)));
  }
  if (b && !view_.backgroundError().isEmpty()) emit message(tr("slice image not shown: %1").arg(view_.backgroundError()));
}

}  // namespace needlelab::ui
