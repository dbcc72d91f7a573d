#include "slice_view.h"

#include <QGraphicsEllipseItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QScrollBar>
#include <QWheelEvent>
#include <cmath>

namespace needlelab::ui {

namespace {

constexpr double kBandHalfHeightMm = 40.0;  // lateral extent drawn for the layer bands
constexpr double kHolePitchMm = 5.0;        // template hole grid
constexpr double kTemplateHalfHeightMm = 30.0;
constexpr double kTargetRadiusPx = 6.0;

/// Green (λ = 1) through yellow to red (λ <= λ_warn): tissue compression along the shaft.
QColor compressionColor(double lambda, double lambda_warn) {
  const double t = std::clamp((1.0 - lambda) / (1.0 - lambda_warn), 0.0, 1.0);
  return QColor::fromHsvF((1.0 - t) * 0.33, 0.9, 0.85);
}

}  // namespace

SliceView::SliceView(QWidget* parent) : QGraphicsView(parent) {
  setScene(new QGraphicsScene(this));
  setRenderHint(QPainter::Antialiasing);
  setMouseTracking(true);
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setBackgroundBrush(QColor(250, 250, 250));
  setMinimumSize(400, 300);
}

QPointF SliceView::toScene(double x_mm, double y_mm) const {
  return {x_mm, -y_mm * exaggeration_};
}

QPointF SliceView::toMm(const QPointF& s) const { return {s.x(), -s.y() / exaggeration_}; }

void SliceView::setPhantom(const Phantom& phantom) {
  phantom_ = phantom;
  rebuild();
}

void SliceView::setOverlay(const SliceOverlay& overlay) {
  overlay_ = overlay;
  rebuild();
}

void SliceView::setTargetInfo(const QMap<int, TargetInfo>& info) {
  info_ = info;
  rebuild();
}

void SliceView::setSelectedTarget(int id) {
  selected_ = id;
  rebuild();
}

void SliceView::setLateralExaggeration(double factor) {
  exaggeration_ = std::max(0.1, factor);
  rebuild();
  viewport()->update();
}

void SliceView::fitAll() {
  const double x_end =
      phantom_.scene.tissue.layers.empty() ? 80.0 : phantom_.scene.tissue.layers.back().x_end_mm;
  const double x0 = std::min(phantom_.scene.needle_template.x_mm, 0.0) - 10.0;
  const QRectF r(QPointF(x0, -kBandHalfHeightMm * 0.5 * std::min(exaggeration_, 2.0)),
                 QPointF(x_end + 10.0, kBandHalfHeightMm * 0.5 * std::min(exaggeration_, 2.0)));
  fitInView(r, Qt::KeepAspectRatio);
}

void SliceView::rebuild() {
  QGraphicsScene* s = scene();
  s->clear();
  const double e = exaggeration_;
  const double band = kBandHalfHeightMm * e;
  QFont label_font;
  label_font.setPointSizeF(8);

  // Tissue layer bands with their names.
  const std::vector<Layer>& layers = phantom_.scene.tissue.layers;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = layers[i];
    const QColor fill = QColor::fromHsv(30 + 25 * static_cast<int>(i), 40, 245 - 8 * (i % 2));
    s->addRect(QRectF(l.x_start_mm, -band, l.x_end_mm - l.x_start_mm, 2 * band), QPen(QColor(200, 190, 180), 0), fill);
    auto* t = s->addSimpleText(QString::fromStdString(l.name), label_font);
    t->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    t->setPos(l.x_start_mm + 0.3, -band);
    t->setBrush(QColor(90, 80, 70));
  }
  // Organ outlines.
  for (const Organ& o : phantom_.organs) {
    QPolygonF poly;
    for (const auto& p : o.outline_mm) poly << toScene(p[0], p[1]);
    s->addPolygon(poly, QPen(QColor(120, 60, 140), 0), QColor(180, 120, 200, 40));
    auto* t = s->addSimpleText(QString::fromStdString(o.name), label_font);
    t->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    t->setPos(poly.boundingRect().center());
    t->setBrush(QColor(120, 60, 140));
  }
  // Template with its hole grid.
  const TemplateParams& tp = phantom_.scene.needle_template;
  if (tp.enabled) {
    s->addRect(QRectF(tp.x_mm - 1.5, -kTemplateHalfHeightMm * e, 3.0, 2 * kTemplateHalfHeightMm * e),
               QPen(QColor(90, 90, 90), 0), QColor(200, 200, 200));
    for (double y = -kTemplateHalfHeightMm; y <= kTemplateHalfHeightMm + 1e-9; y += kHolePitchMm) {
      s->addLine(QLineF(toScene(tp.x_mm - 1.5, y), toScene(tp.x_mm + 1.5, y)), QPen(QColor(60, 60, 60), 0));
    }
    auto* t = s->addSimpleText("template", label_font);
    t->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    t->setPos(tp.x_mm - 4.0, -kTemplateHalfHeightMm * e - 4.0);
  }
  // Paths: rest path (cut tissue), desired path, tip trace.
  auto polyline = [&](const QVector<QPointF>& mm, const QPen& pen) {
    for (int i = 1; i < mm.size(); ++i) {
      s->addLine(QLineF(toScene(mm[i - 1].x(), mm[i - 1].y()), toScene(mm[i].x(), mm[i].y())), pen);
    }
  };
  QVector<QPointF> rest;
  for (const ContactPoint& c : overlay_.rest_path) rest.append({c.x_mm, c.r_mm});
  QPen rest_pen(QColor(120, 120, 120), 0, Qt::DashLine);
  polyline(rest, rest_pen);
  QPen desired_pen(QColor(30, 90, 200), 0, Qt::DotLine);
  desired_pen.setCosmetic(true);
  desired_pen.setWidthF(1.5);
  polyline(overlay_.desired_path, desired_pen);
  QPen trace_pen(QColor(255, 127, 14));
  trace_pen.setCosmetic(true);
  trace_pen.setWidthF(1.5);
  polyline(overlay_.tip_trace, trace_pen);
  // Needle coloured by compression; over-compressed stretches drawn thicker.
  const NeedleShape& n = overlay_.needle;
  for (std::size_t i = 1; i < n.x_mm.size(); ++i) {
    const double lambda = std::min(n.stretch[i - 1], n.stretch[i]);
    QPen pen(compressionColor(lambda, overlay_.lambda_warn));
    pen.setCosmetic(true);
    pen.setWidthF(lambda < overlay_.lambda_warn ? 5.0 : 2.5);
    s->addLine(QLineF(toScene(n.x_mm[i - 1], n.y_mm[i - 1]), toScene(n.x_mm[i], n.y_mm[i])), pen);
  }
  // Targets.
  for (const Target& t : phantom_.targets) {
    const bool sel = t.id == selected_;
    auto* dot = s->addEllipse(QRectF(-kTargetRadiusPx, -kTargetRadiusPx, 2 * kTargetRadiusPx,
                                     2 * kTargetRadiusPx),
                              QPen(sel ? Qt::black : QColor(150, 0, 0), sel ? 2.5 : 1.2),
                              sel ? QColor(255, 60, 60) : QColor(255, 150, 150));
    dot->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    dot->setPos(toScene(t.depth_mm, t.y_mm));
    dot->setData(0, t.id);
    dot->setZValue(10);
    QString tip = QString("Target %1%2\ndepth %3 mm, y %4 mm")
                      .arg(t.id)
                      .arg(t.name.empty() ? "" : " (" + QString::fromStdString(t.name) + ")")
                      .arg(t.depth_mm, 0, 'f', 2)
                      .arg(t.y_mm, 0, 'f', 2);
    if (info_.contains(t.id)) {
      tip += QString("\nentry offset %1 mm, nearest hole %2 mm")
                 .arg(info_[t.id].y_entry_mm, 0, 'f', 2)
                 .arg(info_[t.id].nearest_hole_mm, 0, 'f', 0);
    }
    dot->setToolTip(tip);
    auto* label = s->addSimpleText(QString::number(t.id), label_font);
    label->setFlag(QGraphicsItem::ItemIgnoresTransformations);
    label->setPos(toScene(t.depth_mm, t.y_mm) + QPointF(0.6, 0));
    label->setZValue(10);
  }
  s->setSceneRect(s->itemsBoundingRect().adjusted(-20, -20, 20, 20));
}

int SliceView::targetAt(const QPoint& viewPos) const {
  for (QGraphicsItem* item : items(viewPos)) {
    if (item->data(0).isValid()) return item->data(0).toInt();
  }
  return -1;
}

void SliceView::wheelEvent(QWheelEvent* e) {
  const double f = std::pow(1.0015, e->angleDelta().y());
  scale(f, f);
}

void SliceView::mousePressEvent(QMouseEvent* e) {
  press_pos_ = last_pos_ = e->pos();
  if (e->button() == Qt::RightButton || e->button() == Qt::MiddleButton) {
    panning_ = true;
    setCursor(Qt::ClosedHandCursor);
    return;
  }
  if (e->button() == Qt::LeftButton) {
    dragging_ = targetAt(e->pos());
    if (dragging_ >= 0) {
      selected_ = dragging_;
      emit targetSelected(dragging_);
      rebuild();
    }
  }
}

void SliceView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF mm = toMm(mapToScene(e->pos()));
  emit mouseMovedMm(mm.x(), mm.y());
  if (panning_) {
    const QPoint d = e->pos() - last_pos_;
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
    verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
  } else if (dragging_ >= 0) {
    // Move the dot only; the model changes on release (one undoable edit per drag).
    for (QGraphicsItem* item : scene()->items()) {
      if (item->data(0).isValid() && item->data(0).toInt() == dragging_) item->setPos(mapToScene(e->pos()));
    }
  }
  last_pos_ = e->pos();
}

void SliceView::mouseReleaseEvent(QMouseEvent* e) {
  const QPointF mm = toMm(mapToScene(e->pos()));
  const bool moved = (e->pos() - press_pos_).manhattanLength() > 3;
  if (panning_) {
    panning_ = false;
    unsetCursor();
  } else if (dragging_ >= 0) {
    const int id = dragging_;
    dragging_ = -1;
    if (moved) emit moveTargetRequested(id, mm.x(), mm.y());
  } else if (e->button() == Qt::LeftButton && !moved) {
    emit addTargetRequested(mm.x(), mm.y());
  }
}

void SliceView::keyPressEvent(QKeyEvent* e) {
  if ((e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) && selected_ >= 0) {
    emit deleteTargetRequested(selected_);
    return;
  }
  QGraphicsView::keyPressEvent(e);
}

void SliceView::drawForeground(QPainter* p, const QRectF&) {
  // Overlays in viewport pixels: compression legend and the exaggeration factor.
  p->save();
  p->resetTransform();
  QFont f = font();
  f.setPointSizeF(8);
  p->setFont(f);
  const int x = 10, y = viewport()->height() - 28, w = 140, h = 10;
  for (int i = 0; i < w; ++i) {
    const double lambda = 1.0 - (1.0 - overlay_.lambda_warn) * i / (w - 1.0);
    p->setPen(compressionColor(lambda, overlay_.lambda_warn));
    p->drawLine(x + i, y, x + i, y + h);
  }
  p->setPen(Qt::black);
  p->drawText(x, y - 3, "tissue stretch λ along the shaft");
  p->drawText(x, y + h + 11, "1.0");
  p->drawText(x + w - 40, y + h + 11, QString("≤ %1 over").arg(overlay_.lambda_warn));
  if (std::abs(exaggeration_ - 1.0) > 1e-9) {
    p->setPen(QColor(180, 0, 0));
    p->drawText(10, 16, QString("lateral (y) exaggerated %1×").arg(exaggeration_));
  }
  p->restore();
}

}  // namespace needlelab::ui
