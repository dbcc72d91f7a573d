#include "slice_view.h"
#include "slice_view_style.h"
#include "run_charts.h"

#include <limits>

#include <QAction>
#include <QApplication>
#include <QCursor>
#include <QDateTime>
#include <QLocale>
#include <QGraphicsEllipseItem>
#include <QGraphicsLineItem>
#include <QGraphicsPathItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsRectItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QGraphicsPixmapItem>
#include <QPainterPath>
#include <QScrollBar>
#include <QSignalBlocker>
#include <QWheelEvent>
#include <cmath>

namespace needlelab::ui {

using slice_style::compressionColor;
using slice_style::kTargetRadiusPx;
using slice_style::layerColor;

namespace {

constexpr double kBandHalfHeightMm = 40.0;  // lateral extent drawn for the layer bands
constexpr double kTemplateHalfHeightMm = 30.0;
constexpr qint64 kActivationClickMs = 300;  // a press this soon after activation only activates

/// When did the window last become active (ms since epoch), by window.
QMap<const QWidget*, qint64>& activations() {
  static QMap<const QWidget*, qint64> m;
  return m;
}

/// Records window activations (a click that activates a window must not add a target).
class ActivationWatcher : public QObject {
 public:
  using QObject::QObject;
  bool eventFilter(QObject* o, QEvent* e) override {
    if (e->type() == QEvent::WindowActivate) {
      if (auto* w = qobject_cast<QWidget*>(o)) activations()[w] = QDateTime::currentMSecsSinceEpoch();
    }
    return false;
  }
};

}  // namespace

SliceView::SliceView(QWidget* parent) : QGraphicsView(parent) {
  setScene(new QGraphicsScene(this));
  setRenderHint(QPainter::Antialiasing);
  setMouseTracking(true);
  setTransformationAnchor(QGraphicsView::AnchorViewCenter);  // zoomAt() anchors at the cursor
  setViewportUpdateMode(QGraphicsView::FullViewportUpdate);  // overlays are in viewport pixels
  setBackgroundBrush(QColor(250, 250, 250));
  setMinimumSize(300, 220);
  setToolTip({});
  // The dynamic items, made once and updated in place.
  QPen rest_pen(QColor(120, 120, 120), 0, Qt::DashLine);
  rest_ = scene()->addPath({}, rest_pen);
  QPen desired_pen(RunCharts::kPlannedPathColor, 1.5, Qt::DotLine);  // the charts' colour too
  desired_pen.setCosmetic(true);
  desired_ = scene()->addPath({}, desired_pen);
  QPen trace_pen(QColor(255, 127, 14), 1.5);
  trace_pen.setCosmetic(true);
  trace_ = scene()->addPath({}, trace_pen);
  QPen predicted_pen(QColor(214, 39, 40), 1.5, Qt::DotLine);
  predicted_pen.setCosmetic(true);
  predicted_ = scene()->addPath({}, predicted_pen);
  for (QGraphicsItem* i : {static_cast<QGraphicsItem*>(rest_), static_cast<QGraphicsItem*>(desired_),
                           static_cast<QGraphicsItem*>(trace_), static_cast<QGraphicsItem*>(predicted_)}) {
    i->setZValue(5);
  }
  QPen flip_pen(QColor(148, 52, 200), 2.5);
  flip_pen.setCosmetic(true);
  bevel_flips_ = scene()->addPath({}, flip_pen);
  bevel_flips_->setZValue(7);
  QPen warn_pen(QColor(255, 110, 0, 150), 8.0, Qt::SolidLine, Qt::RoundCap);
  warn_pen.setCosmetic(true);
  warn_ = scene()->addPath({}, warn_pen);
  warn_->setZValue(4);
  // The legends' and the distance tool's toggles (the window's View menu shows them too).
  legends_action_ = new QAction(tr("Show slice &legends"), this);
  legends_action_->setObjectName("slice_legends");
  legends_action_->setCheckable(true);
  legends_action_->setChecked(true);
  legends_action_->setToolTip(tr("The layer and line legend and the compression bar (they move out of the targets' way)"));
  connect(legends_action_, &QAction::toggled, this, [this] { viewport()->update(); });
  measure_action_ = new QAction(tr("&Measure distance (Shift+drag)"), this);
  measure_action_->setObjectName("measure");
  measure_action_->setCheckable(true);
  measure_action_->setToolTip(tr("Drag on the slice to measure a distance in mm (also Shift+drag); Escape or a click clears it"));
  connect(measure_action_, &QAction::toggled, this, [this](bool on) {
    setTool(on ? Tool::kMeasure : Tool::kTargets);
  });
}

QPointF SliceView::sceneAt(const QPointF& viewport_pos) const {
  return viewportTransform().inverted().map(viewport_pos);
}

void setPathOrHide(QGraphicsPathItem* item, const QPainterPath& path) {
  item->setPath(path);
  item->setVisible(!path.isEmpty());
}

QPointF SliceView::toScene(double x_mm, double y_mm) const {
  return {x_mm, -y_mm * exaggeration_};
}

QPointF SliceView::toMm(const QPointF& s) const { return {s.x(), -s.y() / exaggeration_}; }

int SliceView::itemCount() const { return static_cast<int>(scene()->items().size()); }

double SliceView::drawnTemplateCentreMm() const {
  if (template_items_.empty()) return std::numeric_limits<double>::quiet_NaN();
  return toMm(template_items_.front().first->sceneBoundingRect().center()).y();
}

void SliceView::setPhantom(const Phantom& phantom) {
  const bool statics_changed = phantom.scene.tissue.layers != phantom_.scene.tissue.layers ||
                               phantom.organs != phantom_.organs ||
                               phantom.scene.needle_template != phantom_.scene.needle_template ||
                               phantom.background != phantom_.background || static_builds_ == 0;
  // The image file is read when it changes (not when only its placement does).
  const QString file = phantom.background ? QString::fromStdString(phantom.background->file) : QString();
  const int frame = phantom.background ? phantom.background->frame : 0;
  if (file != background_file_ || frame != background_frame_) {
    background_file_ = file;
    background_frame_ = frame;
    background_ = {};
    background_error_.clear();
    if (!file.isEmpty()) loadSliceImage(file, background_, &background_error_, frame);
  }
  phantom_ = phantom;
  if (statics_changed) rebuildStatic();
  rebuildTargets();
}

void SliceView::setOverlay(const SliceOverlay& overlay) {
  overlay_ = overlay;
  updateDynamic();
}

void SliceView::setTargetInfo(const QMap<int, TargetInfo>& info) {
  info_ = info;
  rebuildTargets();
}

void SliceView::setSelectedTarget(int id) {
  selected_ = id;
  restyleTargets();
}

void SliceView::setLateralExaggeration(double factor) {
  const double f = std::max(0.1, factor);
  if (f == exaggeration_) return;
  const QPointF centre = toMm(mapToScene(viewport()->rect().center()));
  exaggeration_ = f;
  rebuildStatic();
  rebuildTargets();
  updateDynamic();
  centerOn(toScene(centre.x(), centre.y()));
  viewport()->update();
}

void SliceView::fitAll() {
  QRectF r;
  for (QGraphicsItem* i : static_items_) r |= i->sceneBoundingRect();
  for (QGraphicsItem* i : {static_cast<QGraphicsItem*>(rest_), static_cast<QGraphicsItem*>(desired_),
                           static_cast<QGraphicsItem*>(trace_)}) {
    if (!i->boundingRect().isEmpty()) r |= i->sceneBoundingRect();
  }
  for (QGraphicsLineItem* l : needle_) {
    if (l->isVisible()) r |= l->sceneBoundingRect();
  }
  if (r.isEmpty()) r = QRectF(-30, -40, 120, 80);
  if (isExaggerated()) {
    // Exaggerated, the whole scene is a thin strip: keep its depth range and fit the height
    // to the needle and the targets, where the enlarged lateral detail is.
    QRectF detail;
    for (const QGraphicsEllipseItem* d : dots_) detail |= d->sceneBoundingRect();
    if (!trace_->boundingRect().isEmpty()) detail |= trace_->sceneBoundingRect();
    const std::vector<Layer>& layers = phantom_.scene.tissue.layers;
    if (!detail.isEmpty() && !layers.empty()) {
      // From just before the template to just past the tissue; 5 mm either side, exaggerated.
      const double left = toScene(std::min(phantom_.scene.needle_template.x_mm, 0.0) - 10.0, 0.0).x();
      const double right = toScene(layers.back().x_end_mm + 5.0, 0.0).x();
      const double pad = 5.0 * exaggeration_;
      r = QRectF(QPointF(left, detail.top() - pad), QPointF(right, detail.bottom() + pad));
    }
  }
  // Room for the rulers and legends drawn over the edges.
  const double mx = 0.04 * r.width(), my = 0.08 * r.height();
  scene_rect_grown_ = false;
  setSceneRect(QRectF());  // the scene's own rect again
  fitInView(r.adjusted(-mx - 8, -my - 6, mx, my), Qt::KeepAspectRatio);
}

void SliceView::rebuildStatic() {
  ++static_builds_;
  QGraphicsScene* s = scene();
  for (QGraphicsItem* i : static_items_) {
    s->removeItem(i);
    delete i;
  }
  static_items_.clear();
  template_items_.clear();
  layer_items_.clear();
  organ_items_.clear();
  const double e = exaggeration_;
  const double band = kBandHalfHeightMm * e;
  QFont label_font;
  label_font.setPointSizeF(8);

  // The slice image, under everything, at true scale (and exaggerated with the rest).
  background_item_ = nullptr;
  const bool has_image = phantom_.background && !background_.image.isNull();
  if (has_image) {
    const BackgroundImage& b = *phantom_.background;
    const std::array<double, 2> sp = effectiveSpacing(b, background_);
    auto* item = s->addPixmap(QPixmap::fromImage(background_.image));
    item->setTransformationMode(Qt::SmoothTransformation);
    // Pixel (i, j)'s centre at (x0 + i·sx, y0 − j·sy): the item's (i + ½, j + ½).
    item->setTransform(QTransform::fromScale(sp[0], sp[1] * e));
    item->setPos(toScene(b.origin_mm[0] - 0.5 * sp[0], b.origin_mm[1] + 0.5 * sp[1]));
    item->setOpacity(b.opacity);
    item->setZValue(-10);
    item->setToolTip(tr("%1\n%2 × %3 pixels, %4 × %5 mm per pixel")
                         .arg(QString::fromStdString(b.file))
                         .arg(background_.image.width())
                         .arg(background_.image.height())
                         .arg(sp[0])
                         .arg(sp[1]));
    background_item_ = item;
    static_items_.push_back(item);
  }

  // Tissue layer bands (their names are in the legend, never on the bands); see-through
  // over a slice image.
  const std::vector<Layer>& layers = phantom_.scene.tissue.layers;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = layers[i];
    QColor fill = layerColor(i);
    if (has_image) fill.setAlpha(60);
    auto* r = s->addRect(QRectF(l.x_start_mm, -band, l.x_end_mm - l.x_start_mm, 2 * band),
                         QPen(QColor(200, 190, 180), 0), fill);
    r->setToolTip(tr("%1: %2–%3 mm, μ %4 Pa, α %5")
                      .arg(QString::fromStdString(l.name))
                      .arg(l.x_start_mm)
                      .arg(l.x_end_mm)
                      .arg(l.mu_pa)
                      .arg(l.alpha));
    r->setZValue(0);
    static_items_.push_back(r);
    layer_items_.push_back(r);
  }
  // Organ outlines.
  for (const Organ& o : phantom_.organs) {
    QPolygonF poly;
    for (const auto& p : o.outline_mm) poly << toScene(p[0], p[1]);
    auto* item = s->addPolygon(poly, QPen(QColor(120, 60, 140), 0), QColor(180, 120, 200, 40));
    item->setZValue(1);
    item->setData(1, QString::fromStdString("organ:" + o.name));
    static_items_.push_back(item);
    // Its planned place, shown only while moving tissue has carried it away.
    QPen faint(QColor(120, 60, 140, 110), 0, Qt::DashLine);
    auto* planned = s->addPolygon(poly, faint, Qt::NoBrush);
    planned->setZValue(1);
    planned->setVisible(false);
    planned->setData(1, QString::fromStdString("planned:" + o.name));
    static_items_.push_back(planned);
    auto* t = s->addSimpleText(QString::fromStdString(o.name), label_font);
    t->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    const QRectF b = poly.boundingRect();
    // The biopsy organ's name inside it, just under its top and centred, in pixels (the
    // targets run through its middle); the thin organs' names beside them.
    if (o.biopsy) t->setTransform(QTransform::fromTranslate(-0.5 * t->boundingRect().width(), 2.0));
    t->setPos(o.biopsy ? QPointF(b.center().x(), b.top()) : b.topRight());
    t->setBrush(QColor(120, 60, 140));
    t->setZValue(2);
    static_items_.push_back(t);
    organ_items_.push_back({item, planned, t, t->pos()});
  }
  // Template with its hole grid.
  const TemplateParams& tp = phantom_.scene.needle_template;
  if (tp.enabled) {
    auto* r = s->addRect(QRectF(tp.x_mm - 1.5, -kTemplateHalfHeightMm * e, 3.0, 2 * kTemplateHalfHeightMm * e),
                         QPen(QColor(90, 90, 90), 0), QColor(200, 200, 200));
    r->setToolTip(tr("Template at x = %1 mm, holes every %2 mm, row 0 at y = %3 mm (at its start; it "
                     "is drawn where its input moves it)")
                      .arg(tp.x_mm)
                      .arg(tp.hole_pitch_mm)
                      .arg(tp.reference_row_y_mm));
    static_items_.push_back(r);
    template_items_.emplace_back(r, r->pos());
    // The hole rows: reference + k·pitch on the template's face.
    const int k0 = static_cast<int>(std::ceil((-kTemplateHalfHeightMm - tp.reference_row_y_mm) / tp.hole_pitch_mm));
    const int k1 = static_cast<int>(std::floor((kTemplateHalfHeightMm - tp.reference_row_y_mm) / tp.hole_pitch_mm));
    for (int k = k0; k <= k1; ++k) {
      const double y = tp.reference_row_y_mm + k * tp.hole_pitch_mm;
      QGraphicsItem* hole = s->addLine(QLineF(toScene(tp.x_mm - 1.5, y), toScene(tp.x_mm + 1.5, y)), QPen(QColor(60, 60, 60), 0));
      static_items_.push_back(hole);
      template_items_.emplace_back(hole, hole->pos());
    }
    auto* t = s->addSimpleText(tr("template"), label_font);
    t->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    // Anchored at the plate's top centre, the text 3 px above it, offset in pixels (not in
    // mm) so that it stays there at every zoom.
    const QRectF tb = t->boundingRect();
    t->setTransform(QTransform::fromTranslate(-0.5 * tb.width(), -tb.height() - 3.0));
    t->setPos(toScene(tp.x_mm, kTemplateHalfHeightMm));
    static_items_.push_back(t);
    template_items_.emplace_back(t, t->pos());
  }
  s->setSceneRect(QRectF(-260, -band - 40, 420, 2 * band + 80));
  if (scene_rect_grown_) setSceneRect(sceneRect() | s->sceneRect());  // keep the zoom's room
  placeMovingTissue();  // a rebuild mid-run keeps the moved tissue where it is
}

void SliceView::rebuildTargets() {
  QGraphicsScene* s = scene();
  for (std::vector<QGraphicsEllipseItem*>* items : {&dots_, &planned_dots_}) {
    for (QGraphicsEllipseItem* d : *items) {
      s->removeItem(d);
      delete d;
    }
    items->clear();
  }
  for (const Target& t : phantom_.targets) {
    auto* dot = s->addEllipse(QRectF(-kTargetRadiusPx, -kTargetRadiusPx, 2 * kTargetRadiusPx,
                                     2 * kTargetRadiusPx));
    dot->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    dot->setPos(toScene(t.depth_mm, t.y_mm));
    dot->setData(0, t.id);
    dot->setZValue(10);
    const QLocale shown;  // the window's locale
    QString tip = tr("Target %1%2\ndepth %3 mm, y %4 mm")
                      .arg(QString::number(t.id), t.name.empty() ? QString() : " (" + QString::fromStdString(t.name) + ")",
                           shown.toString(t.depth_mm, 'f', 2), shown.toString(t.y_mm, 'f', 2));
    if (info_.contains(t.id)) {
      const TargetInfo& i = info_[t.id];
      tip += "\n" + tr("entry offset %1 mm, template %2").arg(shown.toString(i.y_entry_mm, 'f', 2), i.hole);
      for (const QString& w : i.warnings) tip += "\n\u26a0 " + w;
    }
    dot->setToolTip(tip);
    dots_.push_back(dot);
    // Its planned place, a faint ring shown while moving tissue has carried it away.
    auto* planned = s->addEllipse(dot->rect(), QPen(QColor(150, 0, 0, 110), 1.0, Qt::DashLine), Qt::NoBrush);
    planned->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    planned->setPos(dot->pos());
    planned->setZValue(9);
    planned->setVisible(false);
    planned->setData(1, QString("planned target %1").arg(t.id));
    planned_dots_.push_back(planned);
  }
  placeMovingTissue();
  restyleTargets();
}

void SliceView::restyleTargets() {
  for (QGraphicsEllipseItem* dot : dots_) {
    const int id = dot->data(0).toInt();
    const bool sel = id == selected_;
    const bool warned = info_.contains(id) && !info_[id].warnings.isEmpty();
    dot->setPen(sel      ? QPen(Qt::black, 2.5)
                : warned ? QPen(QColor(230, 120, 0), 2.5)  // a warning: an orange ring
                         : QPen(QColor(150, 0, 0), 1.2));
    dot->setBrush(sel ? QColor(255, 60, 60) : QColor(255, 150, 150));
    dot->setZValue(sel ? 11 : 10);
  }
  viewport()->update();
}

void SliceView::placeMovingTissue() {
  const TissueMotionState& m = overlay_.motion;
  const std::vector<Layer>& planned = phantom_.scene.tissue.layers;
  const bool moving = m.active() && m.layers.size() == planned.size();
  const auto now = [&](double x, double y) {
    if (!moving) return toScene(x, y);
    const std::array<double, 2> p = movedPoint(planned, m, x, y);
    return toScene(p[0], p[1]);
  };
  for (std::size_t i = 0; i < layer_items_.size() && i < planned.size(); ++i) {
    const Layer& l = moving ? m.layers[i] : planned[i];
    QRectF r = layer_items_[i]->rect();
    r.setLeft(l.x_start_mm);
    r.setRight(l.x_end_mm);
    layer_items_[i]->setRect(r);
  }
  for (std::size_t k = 0; k < organ_items_.size() && k < phantom_.organs.size(); ++k) {
    OrganItems& o = organ_items_[k];
    QPolygonF poly;
    for (const auto& p : phantom_.organs[k].outline_mm) poly << now(p[0], p[1]);
    const QPointF shift = poly.boundingRect().center() - o.planned->polygon().boundingRect().center();
    o.now->setPolygon(poly);
    o.label->setPos(o.label_pos + shift);
    o.planned->setVisible(QLineF(QPointF(), shift).length() > 1e-9);
  }
  for (std::size_t j = 0; j < dots_.size() && j < phantom_.targets.size(); ++j) {
    const Target& t = phantom_.targets[j];
    const QPointF p = now(t.depth_mm, t.y_mm);
    dots_[j]->setPos(p);
    planned_dots_[j]->setVisible(QLineF(p, planned_dots_[j]->pos()).length() > 1e-9);
  }
}

void SliceView::updateDynamic() {
  placeMovingTissue();
  auto path = [&](const QVector<QPointF>& mm) {
    QPainterPath p;
    for (int i = 0; i < mm.size(); ++i) {
      const QPointF q = toScene(mm[i].x(), mm[i].y());
      if (i == 0) {
        p.moveTo(q);
      } else {
        p.lineTo(q);
      }
    }
    return p;
  };
  // The template where its input has moved it.
  const double template_dy = toScene(0.0, overlay_.template_shift_mm).y() - toScene(0.0, 0.0).y();
  for (const auto& [item, base] : template_items_) item->setPos(base + QPointF(0.0, template_dy));
  QVector<QPointF> rest;
  for (const ContactPoint& c : overlay_.rest_path) rest.append({c.x_mm, c.r_mm});
  setPathOrHide(rest_, path(rest));
  setPathOrHide(desired_, path(overlay_.desired_path));
  desired_->setPos(0, 0);
  setPathOrHide(trace_, path(overlay_.tip_trace));
  // Where the bevel turned: a tick 1.5 mm across the tip (issue 28).
  QPainterPath flips;
  for (const QPointF& f : overlay_.bevel_flips) {
    flips.moveTo(toScene(f.x(), f.y() - 0.75));
    flips.lineTo(toScene(f.x(), f.y() + 0.75));
  }
  setPathOrHide(bevel_flips_, flips);
  setPathOrHide(predicted_, path(overlay_.predicted_tips));
  QPainterPath warn;
  for (const QLineF& l : overlay_.warning_segments) {
    warn.moveTo(toScene(l.x1(), l.y1()));
    warn.lineTo(toScene(l.x2(), l.y2()));
  }
  setPathOrHide(warn_, warn);
  // The needle: one segment per element, coloured by compression; over-compressed
  // stretches drawn thicker. The items are reused from frame to frame.
  const NeedleShape& n = overlay_.needle;
  const std::size_t segments = n.x_mm.size() > 1 ? n.x_mm.size() - 1 : 0;
  while (needle_.size() < segments) {
    QGraphicsLineItem* l = scene()->addLine(QLineF());
    l->setZValue(6);
    needle_.push_back(l);
  }
  for (std::size_t i = 0; i < needle_.size(); ++i) {
    QGraphicsLineItem* l = needle_[i];
    if (i >= segments) {
      l->setVisible(false);
      continue;
    }
    const double lambda = std::min(n.stretch[i], n.stretch[i + 1]);
    QPen pen(compressionColor(lambda, overlay_.lambda_warn));
    pen.setCosmetic(true);
    pen.setWidthF(lambda < overlay_.lambda_warn ? 5.0 : 2.5);
    l->setPen(pen);
    l->setLine(QLineF(toScene(n.x_mm[i], n.y_mm[i]), toScene(n.x_mm[i + 1], n.y_mm[i + 1])));
    l->setVisible(true);
  }
}

int SliceView::targetAt(const QPoint& viewPos) const {
  for (QGraphicsItem* item : items(viewPos)) {
    if (item->data(0).isValid()) return item->data(0).toInt();
  }
  return -1;
}

QRectF SliceView::visibleMm() const {
  const QRectF s = mapToScene(viewport()->rect()).boundingRect();
  const QPointF a = toMm(s.topLeft()), b = toMm(s.bottomRight());
  return QRectF(QPointF(a.x(), std::min(a.y(), b.y())), QPointF(b.x(), std::max(a.y(), b.y())));
}

void SliceView::wheelEvent(QWheelEvent* e) {
  zoomAt(std::pow(1.0015, e->angleDelta().y()), e->position());
  e->accept();
}

void SliceView::zoomAt(double factor, const QPointF& at) {
  const double now = transform().m11();
  const double f = std::clamp(now * factor, kMinPxPerMm, kMaxPxPerMm) / now;
  if (!(f > 0.0) || f == 1.0) return;
  const QPointF anchor = sceneAt(at);
  const ViewportAnchor kept = transformationAnchor();
  setTransformationAnchor(NoAnchor);
  scale(f, f);
  setTransformationAnchor(kept);
  // The anchor back under `at`: the view may need to show beyond the scene's rect for that
  // (zoomed out, or at its edge), so the rect grows to what is needed, with some room.
  const double sx = transform().m11(), sy = transform().m22();
  const QRectF needed(anchor.x() - at.x() / sx, anchor.y() - at.y() / sy, viewport()->width() / sx,
                      viewport()->height() / sy);
  if (!sceneRect().contains(needed)) {
    const double mx = 0.25 * needed.width(), my = 0.25 * needed.height();
    setSceneRect(sceneRect() | needed.adjusted(-mx, -my, mx, my));
    scene_rect_grown_ = true;
  }
  // Scroll by whole pixels until the anchor sits under `at` (twice: the scroll bars may
  // have appeared and changed the viewport).
  for (int pass = 0; pass < 2; ++pass) {
    const QPointF off = viewportTransform().map(anchor) - at;
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() + qRound(off.x()));
    verticalScrollBar()->setValue(verticalScrollBar()->value() + qRound(off.y()));
  }
  viewport()->update();
}

void SliceView::zoomAtCursor(double factor) {
  const QPoint c = viewport()->mapFromGlobal(QCursor::pos());
  zoomAt(factor, viewport()->rect().contains(c) ? QPointF(c) : QRectF(viewport()->rect()).center());
}

SliceView::Measurement SliceView::measurement() const {
  Measurement m;
  m.shown = measure_shown_;
  m.from_mm = measure_from_mm_;
  m.to_mm = measure_to_mm_;
  m.dx_mm = m.to_mm.x() - m.from_mm.x();
  m.dy_mm = m.to_mm.y() - m.from_mm.y();
  m.length_mm = std::hypot(m.dx_mm, m.dy_mm);
  const QLocale shown;  // the window's locale
  m.text = tr("%1 mm (\u0394x %2, \u0394y %3)")
               .arg(shown.toString(m.length_mm, 'f', 1), shown.toString(m.dx_mm, 'f', 1), shown.toString(m.dy_mm, 'f', 1));
  return m;
}

void SliceView::clearMeasurement() {
  measuring_ = false;
  measure_shown_ = false;
  viewport()->update();
}

void SliceView::showContextMenu(const QPoint& viewport_pos) {
  auto* menu = new QMenu(this);
  menu->setAttribute(Qt::WA_DeleteOnClose);
  menu->addAction(legends_action_);
  menu->addAction(measure_action_);
  menu->addAction(tr("&Clear measurement"), this, &SliceView::clearMeasurement)->setEnabled(measure_shown_);
  menu->addAction(tr("Legends back to their &corners"), this, [this] {
    legend_drop_[0] = legend_drop_[1] = QPoint();
    viewport()->update();
  })->setEnabled(!legend_drop_[0].isNull() || !legend_drop_[1].isNull());
  menu->popup(viewport()->mapToGlobal(viewport_pos));
}

void SliceView::setTool(Tool tool) {
  tool_ = tool;
  picked_mm_.clear();
  moving_image_ = false;
  if (measure_action_->isChecked() != (tool == Tool::kMeasure)) {
    const QSignalBlocker quiet(measure_action_);
    measure_action_->setChecked(tool == Tool::kMeasure);
  }
  if (tool == Tool::kTargets) {
    unsetCursor();
  } else {
    setCursor(tool == Tool::kMoveImage ? Qt::SizeAllCursor : Qt::CrossCursor);
  }
}

void SliceView::mousePressEvent(QMouseEvent* e) {
  press_pos_ = last_pos_ = e->pos();
  // The distance tool: Shift + left drag, or any left drag with Tool::kMeasure.
  if (e->button() == Qt::LeftButton && (tool_ == Tool::kMeasure || (e->modifiers() & Qt::ShiftModifier))) {
    measuring_ = true;
    measure_shown_ = false;
    measure_from_mm_ = measure_to_mm_ = toMm(sceneAt(e->position()));
    viewport()->update();
    return;
  }
  // A legend box is dragged where the user wants it (no target is under one).
  if (e->button() == Qt::LeftButton && tool_ == Tool::kTargets) {
    const auto [layers, bar] = layoutLegends();
    legend_drag_ = layers.contains(e->pos()) ? 0 : bar.contains(e->pos()) ? 1 : -1;
    if (legend_drag_ >= 0) {
      legend_grab_ = e->pos() - (legend_drag_ == 0 ? layers : bar).topLeft();
      setCursor(Qt::ClosedHandCursor);
      return;
    }
  }
  // Another left click clears a measurement (and does nothing else unless it takes a target).
  const bool cleared = e->button() == Qt::LeftButton && measure_shown_;
  if (cleared) clearMeasurement();
  if (e->button() == Qt::LeftButton && tool_ == Tool::kMoveImage) {
    moving_image_ = background_item_ != nullptr && phantom_.background.has_value();
    drag_start_scene_ = mapToScene(e->pos());
    return;
  }
  if (e->button() == Qt::LeftButton && tool_ == Tool::kPickScalePoints) return;  // a point, not a target
  // A click that activated the window only activates it (the window manager delivers it
  // right after activating).
  static ActivationWatcher* watcher = nullptr;
  if (!watcher) watcher = new ActivationWatcher(qApp);
  window()->removeEventFilter(watcher);
  window()->installEventFilter(watcher);
  const qint64 since = QDateTime::currentMSecsSinceEpoch() - activations().value(window(), 0);
  activating_click_ = (since >= 0 && since < kActivationClickMs) || cleared;
  if (e->button() == Qt::RightButton || e->button() == Qt::MiddleButton) {
    panning_ = true;
    setCursor(Qt::ClosedHandCursor);
    return;
  }
  if (e->button() == Qt::LeftButton) {
    dragging_ = targetAt(e->pos());
    if (dragging_ >= 0) {
      selected_ = dragging_;
      drag_start_scene_ = mapToScene(e->pos());
      emit targetSelected(dragging_);
      restyleTargets();
    }
  }
}

void SliceView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF mm = toMm(mapToScene(e->pos()));
  emit mouseMovedMm(mm.x(), mm.y());
  if (legend_drag_ >= 0) {
    legend_drop_[legend_drag_] = e->pos() - legend_grab_;
    viewport()->update();
  } else if (measuring_) {
    measure_to_mm_ = toMm(sceneAt(e->position()));
    measure_shown_ = (e->pos() - press_pos_).manhattanLength() > 3;
    viewport()->update();
  } else if (moving_image_ && background_item_ && phantom_.background) {
    const QPointF here = mapToScene(e->pos());
    const BackgroundImage& b = *phantom_.background;
    const std::array<double, 2> sp = effectiveSpacing(b, background_);
    background_item_->setPos(toScene(b.origin_mm[0] - 0.5 * sp[0], b.origin_mm[1] + 0.5 * sp[1]) + here -
                             drag_start_scene_);
  } else if (panning_) {
    const QPoint d = e->pos() - last_pos_;
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
    verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
  } else if (dragging_ >= 0) {
    // The dot, its label and its planned path follow; the model changes on release (one
    // undoable edit per drag). The plan of a moved target is, to first order, the old one
    // shifted (translation invariance of the straight insertion).
    const QPointF here = mapToScene(e->pos());
    for (QGraphicsEllipseItem* dot : dots_) {
      if (dot->data(0).toInt() == dragging_) dot->setPos(here);
    }
    if (dragging_ == selected_) desired_->setPos(here - drag_start_scene_);
    viewport()->update();
  }
  last_pos_ = e->pos();
}

void SliceView::mouseReleaseEvent(QMouseEvent* e) {
  const QPointF mm = toMm(mapToScene(e->pos()));
  const bool moved = (e->pos() - press_pos_).manhattanLength() > 3;
  if (legend_drag_ >= 0 && e->button() == Qt::LeftButton) {
    if (moved) legend_drop_[legend_drag_] = e->pos() - legend_grab_;
    legend_drag_ = -1;
    unsetCursor();
    viewport()->update();
    return;
  }
  if (measuring_ && e->button() == Qt::LeftButton) {
    measuring_ = false;
    measure_to_mm_ = toMm(sceneAt(e->position()));
    measure_shown_ = moved;  // a click without a drag clears
    viewport()->update();
    return;
  }
  if (tool_ == Tool::kMoveImage && e->button() == Qt::LeftButton) {
    if (!moving_image_) return;
    moving_image_ = false;
    const QPointF a = toMm(drag_start_scene_), b = toMm(mapToScene(e->pos()));
    if (moved) {
      emit imageMoveRequested(b.x() - a.x(), b.y() - a.y());
    } else if (background_item_ && phantom_.background) {
      rebuildStatic();  // a click, not a drag: the image back where it is
    }
    return;
  }
  if (tool_ == Tool::kPickScalePoints && e->button() == Qt::LeftButton && !moved) {
    picked_mm_.push_back(mm);
    if (picked_mm_.size() == 2) {
      const QPointF first = picked_mm_[0], second = picked_mm_[1];
      setTool(Tool::kTargets);
      emit scalePointsPicked(first, second);
    }
    return;
  }
  if (panning_) {
    panning_ = false;
    if (tool_ == Tool::kTargets) {
      unsetCursor();
    } else {
      setCursor(tool_ == Tool::kMoveImage ? Qt::SizeAllCursor : Qt::CrossCursor);
    }
    if (e->button() == Qt::RightButton && !moved) showContextMenu(e->pos());
  } else if (dragging_ >= 0) {
    const int id = dragging_;
    dragging_ = -1;
    if (moved) emit moveTargetRequested(id, mm.x(), mm.y());
  } else if (e->button() == Qt::LeftButton && !moved && !activating_click_) {
    emit addTargetRequested(mm.x(), mm.y());
  }
  activating_click_ = false;
}

void SliceView::keyPressEvent(QKeyEvent* e) {
  if ((e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) && selected_ >= 0) {
    emit deleteTargetRequested(selected_);
    return;
  }
  if (e->key() == Qt::Key_Escape && (measure_shown_ || measuring_)) {
    clearMeasurement();
    return;
  }
  QGraphicsView::keyPressEvent(e);
}

std::vector<TargetLabel> SliceView::layoutLabels() const {
  QFont f = font();
  f.setPointSizeF(8.5);
  const QFontMetrics fm(f);
  // Targets at one spot (within 3 px) share a label: "4, 12".
  struct Group {
    QPoint at;
    QStringList ids;
  };
  std::vector<Group> groups;
  for (const QGraphicsEllipseItem* dot : dots_) {
    const QPoint p = mapFromScene(dot->pos());
    const QString id = QString::number(dot->data(0).toInt());
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return (g.at - p).manhattanLength() <= 3; });
    if (it == groups.end()) {
      groups.push_back({p, {id}});
    } else {
      it->ids << id;
    }
  }
  // Greedy placement around each dot, avoiding the other labels and every dot.
  std::vector<QRect> taken;
  const int r = static_cast<int>(kTargetRadiusPx) + 1;
  for (const Group& g : groups) taken.push_back(QRect(g.at - QPoint(r, r), QSize(2 * r, 2 * r)));
  // ... and the organs' names.
  for (const OrganItems& o : organ_items_) {
    const QGraphicsSimpleTextItem* t = o.label;
    taken.push_back(t->deviceTransform(viewportTransform()).mapRect(t->boundingRect()).toAlignedRect());
  }
  std::vector<TargetLabel> out;
  for (const Group& g : groups) {
    const QString text = g.ids.join(", ");
    const QSize size(fm.horizontalAdvance(text) + 4, fm.height());
    const int w = size.width(), h = size.height();
    QRect chosen;
    for (int ring = 0; ring < 6 && chosen.isNull(); ++ring) {
      const int d = r + 2 + ring * (h + 2);
      const QPoint candidates[] = {{d, -h}, {d, 0}, {-d - w, -h}, {-d - w, 0},
                                   {-w / 2, -d - h}, {-w / 2, d}};
      for (const QPoint& c : candidates) {
        const QRect rect(g.at + c, size);
        if (std::none_of(taken.begin(), taken.end(), [&](const QRect& t) { return t.intersects(rect); })) {
          chosen = rect;
          break;
        }
      }
    }
    if (chosen.isNull()) chosen = QRect(g.at + QPoint(r + 2, -h), size);  // crowded: overlap
    taken.push_back(chosen);
    out.push_back({text, chosen});
  }
  return out;
}

std::vector<TargetLabel> SliceView::targetLabels() const { return layoutLabels(); }

void SliceView::drawForeground(QPainter* p, const QRectF&) {
  // Overlays in viewport pixels: target labels, rulers, legends.
  p->save();
  p->resetTransform();
  QFont f = font();
  f.setPointSizeF(8.5);
  for (const TargetLabel& l : layoutLabels()) {
    const bool sel = l.text.split(", ").contains(QString::number(selected_));
    QFont lf = f;
    lf.setBold(sel);
    p->setFont(lf);
    p->setPen(Qt::NoPen);
    p->setBrush(QColor(255, 255, 255, 200));
    p->drawRect(l.rect);
    p->setPen(sel ? Qt::black : QColor(120, 0, 0));
    p->drawText(l.rect, Qt::AlignCenter, l.text);
  }
  drawMeasurement(p);
  drawRulers(p);
  drawLegends(p);
  p->restore();
}

void SliceView::renderScene(QPainter* painter, QSize out_size) {
  // A twin view of the export's size, never shown on screen: the window's view keeps its
  // zoom, scroll position and size.
  SliceView twin;
  twin.setAttribute(Qt::WA_DontShowOnScreen);
  twin.setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  twin.setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  twin.setFrameShape(QFrame::NoFrame);
  twin.setLateralExaggeration(exaggeration_);
  twin.legendsAction()->setChecked(legends_action_->isChecked());  // as the window shows them
  twin.setPhantom(phantom_);
  twin.setTargetInfo(info_);
  twin.setSelectedTarget(selected_);
  twin.setOverlay(overlay_);
  twin.resize(out_size);
  twin.show();
  twin.fitAll();
  twin.viewport()->render(painter);
}

}  // namespace needlelab::ui
