#pragma once

#include <QGraphicsView>
#include <QMap>
#include <QPointF>
#include <QVector>

#include "phantom/phantom.h"
#include "sim/needle_model.h"

namespace needlelab::ui {

/// What the slice view draws besides the phantom: the needle and the paths.
struct SliceOverlay {
  NeedleShape needle;                 ///< Deformed shape with stretch per node.
  std::vector<ContactPoint> rest_path;
  QVector<QPointF> desired_path;      ///< Planned tip path (mm).
  QVector<QPointF> tip_trace;         ///< Tip positions so far (mm).
  double lambda_warn = 0.5;
};

/// Per-target planning information shown on the slice.
struct TargetInfo {
  double y_entry_mm = 0.0;
  double nearest_hole_mm = 0.0;
};

/// The sagittal plane (x to the right, y up, mm): tissue layer bands, organ outlines, the
/// template and its hole grid, the targets, the needle coloured by tissue compression,
/// the rest path, the desired path and the tip's trace. Lateral distances can be
/// exaggerated. Wheel zooms, right or middle drag pans, a left click on tissue asks for a
/// new target, dragging a target asks to move it, Delete asks to remove the selected one.
class SliceView : public QGraphicsView {
  Q_OBJECT

 public:
  explicit SliceView(QWidget* parent = nullptr);

  void setPhantom(const Phantom& phantom);
  void setOverlay(const SliceOverlay& overlay);
  void setTargetInfo(const QMap<int, TargetInfo>& info);
  void setSelectedTarget(int id);
  [[nodiscard]] int selectedTarget() const { return selected_; }
  void setLateralExaggeration(double factor);
  [[nodiscard]] double lateralExaggeration() const { return exaggeration_; }
  /// Fits the tissue and the needle's free end into the view.
  void fitAll();

  /// Scene position of a point in mm (for tests and hit testing).
  [[nodiscard]] QPointF toScene(double x_mm, double y_mm) const;
  [[nodiscard]] QPointF toMm(const QPointF& scene) const;

 signals:
  void addTargetRequested(double x_mm, double y_mm);
  void moveTargetRequested(int id, double x_mm, double y_mm);
  void deleteTargetRequested(int id);
  void targetSelected(int id);
  void mouseMovedMm(double x_mm, double y_mm);

 protected:
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;

 private:
  void rebuild();
  int targetAt(const QPoint& viewPos) const;

  Phantom phantom_;
  SliceOverlay overlay_;
  QMap<int, TargetInfo> info_;
  int selected_ = -1;
  double exaggeration_ = 5.0;
  // Mouse interaction.
  int dragging_ = -1;
  QPointF drag_mm_;
  bool panning_ = false;
  QPoint press_pos_, last_pos_;
};

}  // namespace needlelab::ui
