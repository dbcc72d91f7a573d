#pragma once

#include <QGraphicsView>
#include <QMap>
#include <QPointF>
#include <QLineF>
#include <QStringList>
#include <QVector>
#include <utility>
#include <vector>

#include "phantom/phantom.h"
#include "slice_image.h"
#include "sim/needle_model.h"
#include "tissue/tissue_motion.h"

class QAction;
class QGraphicsEllipseItem;
class QGraphicsItem;
class QGraphicsLineItem;
class QGraphicsPathItem;
class QGraphicsPixmapItem;
class QGraphicsPolygonItem;
class QGraphicsRectItem;
class QGraphicsSimpleTextItem;

namespace needlelab::ui {

/// Gives a path item its path, and hides the item while the path draws nothing (no element,
/// or a lone moveTo). Painted, an empty path is no picture but not nothing: Qt's PDF engine
/// strokes a pen it cannot write as a PDF stroke (one with alpha, as the organ-at-risk
/// warnings') as a filled outline and ends it with "h f" whether or not the outline has a
/// point, and poppler reports that closepath as "No current point in closepath".
void setPathOrHide(QGraphicsPathItem* item, const QPainterPath& path);

/// What the slice view draws besides the phantom: the needle and the paths.
struct SliceOverlay {
  NeedleShape needle;                 ///< Deformed shape with stretch per node.
  std::vector<ContactPoint> rest_path;
  QVector<QPointF> desired_path;      ///< Planned tip path (mm).
  QVector<QPointF> tip_trace;         ///< Tip positions so far (mm).
  QVector<QPointF> bevel_flips;       ///< Tip where the bevel turned by 180° (mm; bevelFlipMarks).
  QVector<QPointF> predicted_tips;    ///< A predictive controller's planned tip path (mm), from the tip.
  QVector<QLineF> warning_segments;   ///< Planned path or needle near an organ at risk (mm).
  double lambda_warn = 0.5;
  /// How far the template has moved from its start (y_template − y_template⁽⁰⁾, mm): the
  /// template and its holes are drawn where they are, so the needle stays in its hole.
  double template_shift_mm = 0.0;
  /// Where moving tissue is now (issue 27; inactive without motion): its layers, organs and
  /// targets are drawn there, with a faint outline at their planned place.
  TissueMotionState motion;
};

/// Per-target planning information shown on the slice.
struct TargetInfo {
  double y_entry_mm = 0.0;
  QString hole;          ///< The template hole, "row 0 −1.02 mm".
  QStringList warnings;  ///< Near organs at risk, outside the biopsy organ.
};

/// One target label as laid out on the viewport (for tests: labels never overlap).
struct TargetLabel {
  QString text;   ///< "9", or "4, 12" for targets drawn at one spot.
  QRect rect;     ///< Viewport pixels.
};

/// The sagittal plane (x to the right, y up, mm): tissue layer bands, organ outlines, the
/// template and its hole grid, the targets, the needle coloured by tissue compression,
/// the rest path, the desired path and the tip's trace, with rulers in mm on both axes and
/// a legend of the layers. True scale by default; lateral distances can be exaggerated
/// (a red banner and frame say so, and the y ruler keeps true millimetres).
///
/// The static scene (bands, organs, template) is built once per phantom or exaggeration
/// change; the needle, paths and targets are items updated in place.
///
/// Wheel zooms about the cursor (the scene point under it stays there), right or middle drag
/// pans, a right click opens a menu (legends, measuring), a left click on tissue asks for a
/// new target (a click that only activates the window does not), dragging a target asks to
/// move it (its label and planned path follow), Delete asks to remove the selected one.
/// Shift + left drag (or any left drag with Tool::kMeasure) measures a distance in mm;
/// Escape or a click clears it. The legend boxes go to a corner (or along an edge) where
/// they cover no target, and can be hidden.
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
  [[nodiscard]] bool isExaggerated() const { return exaggeration_ != 1.0; }
  /// Fits the whole scene: needle base, template, tissue, organs.
  void fitAll();
  /// Zooms by `factor` (> 1 in) keeping the scene point under `viewport_pos` (viewport
  /// pixels) where it is, to within a pixel's rounding; the view's scale stays within
  /// [kMinPxPerMm, kMaxPxPerMm].
  void zoomAt(double factor, const QPointF& viewport_pos);
  /// Zooms about the cursor when it is over the view, else about the view's centre (Ctrl++).
  void zoomAtCursor(double factor);
  static constexpr double kMinPxPerMm = 0.3, kMaxPxPerMm = 400.0;

  /// "Show legends" (checkable, on by default): the layer/line legend and the compression bar.
  [[nodiscard]] QAction* legendsAction() const { return legends_action_; }
  /// "Measure distance" (checkable): a left drag measures instead of editing targets.
  [[nodiscard]] QAction* measureAction() const { return measure_action_; }
  /// The legend boxes as laid out now (viewport pixels); empty when hidden. A box that fits
  /// nowhere without covering a target is left out. A left drag moves a box: it then goes
  /// where it was dropped, or the nearest place that covers no target.
  [[nodiscard]] std::vector<QRect> legendRects() const;

  /// The distance tool's line (true mm, whatever the lateral exaggeration).
  struct Measurement {
    bool shown = false;
    QPointF from_mm, to_mm;
    double length_mm = 0.0, dx_mm = 0.0, dy_mm = 0.0;
    QString text;  ///< As drawn beside the line: "10.0 mm (Δx 6.0, Δy 8.0)".
  };
  [[nodiscard]] Measurement measurement() const;
  void clearMeasurement();

  /// What a left click or drag does: targets (add, select, move), pick the two points of the
  /// image's scale, or move the background image.
  enum class Tool { kTargets, kPickScalePoints, kMoveImage, kMeasure };
  void setTool(Tool tool);
  [[nodiscard]] Tool tool() const { return tool_; }
  /// The background image as drawn (nullptr when there is none or it could not be read),
  /// and why it could not be read.
  [[nodiscard]] const QGraphicsPixmapItem* backgroundItem() const { return background_item_; }
  [[nodiscard]] const QString& backgroundError() const { return background_error_; }
  [[nodiscard]] const LoadedSliceImage& backgroundImage() const { return background_; }

  /// Scene position of a point in mm (for tests and hit testing).
  [[nodiscard]] QPointF toScene(double x_mm, double y_mm) const;
  [[nodiscard]] QPointF toMm(const QPointF& scene) const;

  /// Renders the scene as it would fit a view of `size` pixels (overlays, rulers and
  /// legends included, no scroll bars) into `painter`.
  void renderScene(QPainter* painter, QSize out_size);

  // For tests.
  [[nodiscard]] int staticBuilds() const { return static_builds_; }
  [[nodiscard]] int itemCount() const;
  /// The lateral position (mm) at which the template's plate is drawn: its centre, 0 at the
  /// start, moved with the template's input (NaN without a template).
  [[nodiscard]] double drawnTemplateCentreMm() const;
  /// The target labels as the last paint laid them out.
  [[nodiscard]] std::vector<TargetLabel> targetLabels() const;
  /// The x range (mm) the view shows now.
  [[nodiscard]] QRectF visibleMm() const;

 signals:
  void addTargetRequested(double x_mm, double y_mm);
  void moveTargetRequested(int id, double x_mm, double y_mm);
  void deleteTargetRequested(int id);
  void targetSelected(int id);
  void mouseMovedMm(double x_mm, double y_mm);
  /// The two points of Tool::kPickScalePoints (mm, as the image is placed now).
  void scalePointsPicked(QPointF first_mm, QPointF second_mm);
  /// A drag of Tool::kMoveImage ended: move the image's origin by this much (mm).
  void imageMoveRequested(double dx_mm, double dy_mm);

 protected:
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;

 private:
  void rebuildStatic();
  void rebuildTargets();
  void updateDynamic();
  void restyleTargets();
  int targetAt(const QPoint& viewPos) const;
  [[nodiscard]] std::vector<TargetLabel> layoutLabels() const;
  void drawRulers(QPainter* p) const;
  void drawLegends(QPainter* p) const;
  void drawMeasurement(QPainter* p) const;
  /// Width of the left ruler (px), the legends keep clear of it.
  [[nodiscard]] int leftRulerPx() const;
  /// The legend boxes' sizes (layers and lines, compression bar) in their fonts.
  [[nodiscard]] QSize layersLegendSize() const;
  [[nodiscard]] QSize compressionLegendSize() const;
  /// Where the layer legend and the compression bar go (null where one fits nowhere).
  [[nodiscard]] std::pair<QRect, QRect> layoutLegends() const;
  /// The scene point at a viewport position, unrounded.
  [[nodiscard]] QPointF sceneAt(const QPointF& viewport_pos) const;
  void showContextMenu(const QPoint& viewport_pos);

  Phantom phantom_;
  SliceOverlay overlay_;
  QMap<int, TargetInfo> info_;
  int selected_ = -1;
  double exaggeration_ = 1.0;
  int static_builds_ = 0;
  // Items.
  std::vector<QGraphicsItem*> static_items_;
  /// The template's items (plate, holes, label) and where each sits unshifted.
  std::vector<std::pair<QGraphicsItem*, QPointF>> template_items_;
  QGraphicsPathItem* rest_ = nullptr;
  QGraphicsPathItem* desired_ = nullptr;
  QGraphicsPathItem* trace_ = nullptr;
  QGraphicsPathItem* bevel_flips_ = nullptr;  ///< A tick across the tip where the bevel turned.
  QGraphicsPathItem* predicted_ = nullptr;  ///< Dotted, ahead of the tip.
  QGraphicsPathItem* warn_ = nullptr;  ///< Stretches near organs at risk, under the paths.
  std::vector<QGraphicsLineItem*> needle_;
  std::vector<QGraphicsEllipseItem*> dots_;
  // Moving tissue: the layer bands, each organ (where it is, its planned outline, its name
  // and where that sits as planned) and a ring at each target's planned place.
  std::vector<QGraphicsRectItem*> layer_items_;
  struct OrganItems {
    QGraphicsPolygonItem* now = nullptr;
    QGraphicsPolygonItem* planned = nullptr;
    QGraphicsSimpleTextItem* label = nullptr;
    QPointF label_pos;
  };
  std::vector<OrganItems> organ_items_;
  std::vector<QGraphicsEllipseItem*> planned_dots_;
  void placeMovingTissue();
  // The background image and the tools.
  LoadedSliceImage background_;
  QString background_file_, background_error_;
  int background_frame_ = 0;
  QGraphicsPixmapItem* background_item_ = nullptr;
  Tool tool_ = Tool::kTargets;
  std::vector<QPointF> picked_mm_;
  bool moving_image_ = false;
  // Mouse interaction.
  int dragging_ = -1;
  QPointF drag_start_scene_;
  bool panning_ = false;
  bool activating_click_ = false;
  QPoint press_pos_, last_pos_;
  // Legends and the distance tool.
  QAction* legends_action_ = nullptr;
  QAction* measure_action_ = nullptr;
  bool measuring_ = false;  ///< A measuring drag is under way.
  bool measure_shown_ = false;
  QPoint legend_drop_[2];     ///< Where the user dropped each legend box (top left; null: its corner).
  int legend_drag_ = -1;      ///< The legend box being dragged (0 layers, 1 compression bar).
  QPoint legend_grab_;        ///< Where in the box it was grabbed.
  bool scene_rect_grown_ = false;  ///< zoomAt() gave the view more room than the scene's rect.
  QPointF measure_from_mm_, measure_to_mm_;
};

}  // namespace needlelab::ui
