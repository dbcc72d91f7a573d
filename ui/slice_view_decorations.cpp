// The slice view's decorations drawn over the scene in view pixels: the rulers in mm and the
// legends (layers, compression, marks). Part of SliceView (slice_view.h).

#include <cmath>

#include <QAction>
#include <QLocale>
#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QPainter>
#include <algorithm>

#include "slice_view.h"
#include "slice_view_style.h"

namespace needlelab::ui {

using slice_style::compressionColor;
using slice_style::kRulerPx;
using slice_style::kTargetRadiusPx;
using slice_style::layerColor;

namespace {

/// A tick step of 1, 2 or 5 × 10^k near `raw`.
double niceStep(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * mag >= raw) return f * mag;
  }
  return 10.0 * mag;
}

QString tickText(double v, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  return QLocale().toString(std::abs(v) < 1e-9 ? 0.0 : v, 'f', decimals);  // the window's locale
}

}  // namespace

void SliceView::drawRulers(QPainter* p) const {
  const QRect vp = viewport()->rect();
  const QRectF mm = visibleMm();
  QFont f = font();
  f.setPointSizeF(7.5);
  p->setFont(f);
  const QFontMetrics fm(f);
  const int left = leftRulerPx();
  p->setPen(Qt::NoPen);
  p->setBrush(QColor(255, 255, 255, 215));
  p->drawRect(QRect(0, 0, vp.width(), kRulerPx));
  p->drawRect(QRect(0, kRulerPx, left, vp.height() - kRulerPx));
  p->setPen(QColor(60, 60, 60));
  // x: depth from the skin (mm).
  const double x_step = niceStep(70.0 * mm.width() / std::max(1, vp.width()));
  for (double x = std::ceil(mm.left() / x_step) * x_step; x <= mm.right(); x += x_step) {
    const int px = mapFromScene(toScene(x, 0)).x();
    if (px < left + 4) continue;
    p->drawLine(px, kRulerPx - 5, px, kRulerPx);
    p->drawText(px + 2, kRulerPx - 6, tickText(x, x_step));
  }
  // The axis' name in the rulers' corner, on the x ruler's row (never over the scene).
  p->drawText(QRect(0, 0, left, kRulerPx), Qt::AlignCenter, tr("x [mm]"));
  // y: true millimetres whatever the exaggeration.
  const double y_step = niceStep(45.0 * mm.height() / std::max(1, vp.height()));
  for (double y = std::ceil(mm.top() / y_step) * y_step; y <= mm.bottom(); y += y_step) {
    const int py = mapFromScene(toScene(0, y)).y();
    if (py < kRulerPx + 6) continue;
    p->drawLine(left - 5, py, left, py);
    const QString t = tickText(y, y_step);
    p->drawText(left - 7 - fm.horizontalAdvance(t), py + fm.ascent() / 2 - 1, t);
  }
  // Along the left ruler, read bottom to top, clear of the tick labels' column.
  p->save();
  p->translate(fm.height() - 2, kRulerPx + 6 + fm.horizontalAdvance(tr("y [mm]")));
  p->rotate(-90.0);
  p->drawText(0, 0, tr("y [mm]"));
  p->restore();
  p->setPen(QColor(160, 160, 160));
  p->drawLine(0, kRulerPx, vp.width(), kRulerPx);
  p->drawLine(left, kRulerPx, left, vp.height());
}

namespace {

QFont legendFont(QFont f) {
  f.setPointSizeF(8);
  return f;
}

/// The lines drawn over the layers, as the legend names them, in their own pens.
struct LegendLine {
  QString text;
  QPen pen;
};

/// The layer legend's rows: swatch, name, extent.
QStringList layerRows(const std::vector<Layer>& layers) {
  QStringList rows;
  for (const Layer& l : layers) {
    rows << QString("%1  %2–%3 mm").arg(QString::fromStdString(l.name), QLocale().toString(l.x_start_mm, 'g', QLocale::FloatingPointShortest), QLocale().toString(l.x_end_mm, 'g', QLocale::FloatingPointShortest));
  }
  return rows;
}

constexpr int kBarPx = 140, kBarHeightPx = 9;  // the compression colour bar

/// The exaggeration banner, bottom right, and its text (a null rect at true scale).
std::pair<QRect, QString> exaggerationBanner(const QRect& vp, const QFont& f, double factor) {
  if (factor == 1.0) return {};
  const QString t = SliceView::tr("NOT TO SCALE: lateral distances ×%1 (Ctrl+E)").arg(QLocale().toString(factor, 'g', QLocale::FloatingPointShortest));
  QFont b = f;
  b.setBold(true);
  const QFontMetrics bm(b);
  const int bw = bm.horizontalAdvance(t) + 12, bh = bm.height() + 4;
  return {QRect(vp.width() - bw - 10, vp.height() - bh - 10, bw, bh), t};
}

}  // namespace

int SliceView::leftRulerPx() const {
  QFont f = font();
  f.setPointSizeF(7.5);
  return QFontMetrics(f).horizontalAdvance("−000.0") + 8;
}

QSize SliceView::layersLegendSize() const {
  const QFontMetrics fm(legendFont(font()));
  const QStringList rows = layerRows(phantom_.scene.tissue.layers);
  int w = 0;
  for (const QString& r : rows) w = std::max(w, fm.horizontalAdvance(r));
  for (const QString& t : {tr("planned path"), tr("tip trace"), tr("cut rest path"), tr("bevel turned"),
                           tr("near an organ at risk")}) {
    w = std::max(w, fm.horizontalAdvance(t));
  }
  const int n = static_cast<int>(rows.size()) + 5;
  return {w + 26, (fm.height() + 1) * n + 8};
}

QSize SliceView::compressionLegendSize() const {
  const QFontMetrics fm(legendFont(font()));
  return {kBarPx + 70, kBarHeightPx + 2 * fm.height() + 6};
}

std::pair<QRect, QRect> SliceView::layoutLegends() const {
  if (!legends_action_->isChecked()) return {};
  const QRect vp = viewport()->rect();
  // Inside the rulers, a few pixels from the edges.
  const QRect area(QPoint(leftRulerPx() + 6, kRulerPx + 6), QPoint(vp.right() - 8, vp.bottom() - 8));
  // Never over a target (its dot and a margin) nor the exaggeration banner; over no target
  // label either where there is room.
  std::vector<QRect> hard, soft;
  const int r = static_cast<int>(std::ceil(kTargetRadiusPx)) + 3;
  for (const QGraphicsEllipseItem* d : dots_) {
    if (!d->isVisible()) continue;
    const QPoint c = mapFromScene(d->pos());
    hard.push_back(QRect(c - QPoint(r, r), QSize(2 * r + 1, 2 * r + 1)));
  }
  const QRect banner = exaggerationBanner(vp, legendFont(font()), exaggeration_).first;
  if (!banner.isNull()) hard.push_back(banner.adjusted(-4, -4, 4, 4));
  for (const TargetLabel& l : layoutLabels()) soft.push_back(l.rect);
  // Corners in the order a box prefers them, then along the edges every 12 px.
  enum Corner { kTopRight, kTopLeft, kBottomRight, kBottomLeft };
  const auto place = [&](QSize size, std::initializer_list<Corner> order, QPoint dropped) -> QRect {
    const int x0 = area.left(), x1 = area.right() + 1 - size.width();
    const int y0 = area.top(), y1 = area.bottom() + 1 - size.height();
    if (x1 < x0 || y1 < y0) return {};  // the view is too small for it
    const QPoint corners[] = {{x1, y0}, {x0, y0}, {x1, y1}, {x0, y1}};
    std::vector<QRect> candidates;
    for (Corner c : order) candidates.push_back(QRect(corners[c], size));
    for (int x = x1; x >= x0; x -= 12) {
      candidates.push_back(QRect(QPoint(x, y0), size));
      candidates.push_back(QRect(QPoint(x, y1), size));
    }
    for (int y = y0; y <= y1; y += 12) {
      candidates.push_back(QRect(QPoint(x1, y), size));
      candidates.push_back(QRect(QPoint(x0, y), size));
    }
    // Dropped by the user: there, else the free place nearest to it.
    if (!dropped.isNull()) {
      const QPoint at(std::clamp(dropped.x(), x0, x1), std::clamp(dropped.y(), y0, y1));
      for (int x = x0; x <= x1; x += 12) {
        for (int y = y0; y <= y1; y += 12) candidates.push_back(QRect(QPoint(x, y), size));
      }
      std::stable_sort(candidates.begin(), candidates.end(), [&](const QRect& a, const QRect& b) {
        return (a.topLeft() - at).manhattanLength() < (b.topLeft() - at).manhattanLength();
      });
      candidates.insert(candidates.begin(), QRect(at, size));
    }
    const auto clear_of = [](const QRect& box, const std::vector<QRect>& others) {
      return std::none_of(others.begin(), others.end(), [&](const QRect& o) { return o.intersects(box); });
    };
    for (const bool avoid_labels : {true, false}) {
      for (const QRect& box : candidates) {
        if (clear_of(box, hard) && (!avoid_labels || clear_of(box, soft))) return box;
      }
    }
    return {};  // it would cover a target wherever it went: left out
  };
  const QRect layers = place(layersLegendSize(), {kTopRight, kTopLeft, kBottomRight, kBottomLeft}, legend_drop_[0]);
  if (!layers.isNull()) hard.push_back(layers.adjusted(-4, -4, 4, 4));
  const QRect bar = place(compressionLegendSize(), {kBottomLeft, kBottomRight, kTopLeft, kTopRight}, legend_drop_[1]);
  return {layers, bar};
}

std::vector<QRect> SliceView::legendRects() const {
  std::vector<QRect> out;
  const auto [layers, bar] = layoutLegends();
  for (const QRect& r : {layers, bar}) {
    if (!r.isNull()) out.push_back(r);
  }
  return out;
}

void SliceView::drawLegends(QPainter* p) const {
  const QRect vp = viewport()->rect();
  const QFont f = legendFont(font());
  p->setFont(f);
  const QFontMetrics fm(f);
  const auto [box, bar_box] = layoutLegends();
  // Layers: swatch, name, extent; then the lines drawn over them, in their own pens.
  if (!box.isNull()) {
    const QStringList lines = layerRows(phantom_.scene.tissue.layers);
    const LegendLine kLines[] = {{tr("planned path"), desired_->pen()},
                                 {tr("tip trace"), trace_->pen()},
                                 {tr("cut rest path"), rest_->pen()},
                                 {tr("bevel turned"), bevel_flips_->pen()},
                                 {tr("near an organ at risk"), warn_->pen()}};
    const int line_h = fm.height() + 1;
    p->setPen(QColor(190, 190, 190));
    p->setBrush(QColor(255, 255, 255, 225));
    p->drawRect(box);
    for (int i = 0; i < lines.size(); ++i) {
      const int y = box.top() + 4 + i * line_h;
      p->setPen(QColor(150, 140, 130));
      p->setBrush(layerColor(static_cast<std::size_t>(i)));
      p->drawRect(box.left() + 5, y + 2, 12, line_h - 4);
      p->setPen(QColor(50, 50, 50));
      p->drawText(box.left() + 22, y + fm.ascent(), lines[i]);
    }
    for (std::size_t k = 0; k < std::size(kLines); ++k) {
      const int y = box.top() + 4 + (static_cast<int>(lines.size()) + static_cast<int>(k)) * line_h;
      QPen pen = kLines[k].pen;
      pen.setWidthF(2.0);
      p->setPen(pen);
      p->drawLine(box.left() + 4, y + line_h / 2, box.left() + 18, y + line_h / 2);
      p->setPen(QColor(50, 50, 50));
      p->drawText(box.left() + 22, y + fm.ascent(), kLines[k].text);
    }
  }
  // The compression colour bar.
  if (!bar_box.isNull()) {
    const int x = bar_box.left() + 4, y = bar_box.top() + fm.height() + 4;
    p->setPen(Qt::NoPen);
    p->setBrush(QColor(255, 255, 255, 215));
    p->drawRect(bar_box);
    for (int i = 0; i < kBarPx; ++i) {
      const double lambda = 1.0 - (1.0 - overlay_.lambda_warn) * i / (kBarPx - 1.0);
      p->setPen(compressionColor(lambda, overlay_.lambda_warn));
      p->drawLine(x + i, y, x + i, y + kBarHeightPx);
    }
    p->setPen(Qt::black);
    p->drawText(x, y - 3, tr("needle: tissue stretch λ"));
    p->drawText(x, y + kBarHeightPx + fm.ascent() + 1, QLocale().toString(1.0, 'f', 1));
    p->drawText(x + kBarPx - 30, y + kBarHeightPx + fm.ascent() + 1, QString("≤ %1").arg(QLocale().toString(overlay_.lambda_warn, 'g', QLocale::FloatingPointShortest)));
  }
  // Exaggeration: impossible to miss (shown with the legends hidden too).
  const auto [banner, text] = exaggerationBanner(vp, f, exaggeration_);
  if (!banner.isNull()) {
    QPen frame(QColor(200, 0, 0));
    frame.setWidth(3);
    p->setPen(frame);
    p->setBrush(Qt::NoBrush);
    p->drawRect(vp.adjusted(1, 1, -2, -2));
    QFont b = f;
    b.setBold(true);
    p->setFont(b);
    p->setPen(Qt::NoPen);
    p->setBrush(QColor(200, 0, 0));
    p->drawRect(banner);
    p->setPen(Qt::white);
    p->drawText(banner, Qt::AlignCenter, text);
  }
}

void SliceView::drawMeasurement(QPainter* p) const {
  if (!measure_shown_) return;
  const Measurement m = measurement();
  const QPointF a = viewportTransform().map(toScene(m.from_mm.x(), m.from_mm.y()));
  const QPointF b = viewportTransform().map(toScene(m.to_mm.x(), m.to_mm.y()));
  const QLineF line(a, b);
  // The unit normal of the line, for its end ticks and for its label's side.
  QPointF n(0.0, -1.0);
  if (line.length() > 0.5) {
    const QLineF u = line.normalVector().unitVector();
    n = QPointF(u.dx(), u.dy());
    if (n.y() > 0.0) n = -n;  // the label above the line
  }
  QPen pen(QColor(0, 90, 170), 1.5);
  p->setPen(pen);
  p->setBrush(Qt::NoBrush);
  p->drawLine(line);
  for (const QPointF& e : {a, b}) p->drawLine(e - 5.0 * n, e + 5.0 * n);
  // The length and its components beside the line's middle, on a white box.
  QFont f = font();
  f.setPointSizeF(8.5);
  p->setFont(f);
  const QFontMetrics fm(f);
  const QSizeF size(fm.horizontalAdvance(m.text) + 8, fm.height() + 4);
  const double off = 8.0 + 0.5 * (std::abs(n.x()) * size.width() + std::abs(n.y()) * size.height());
  const QPointF centre = 0.5 * (a + b) + off * n;
  const QRectF box(centre - QPointF(0.5 * size.width(), 0.5 * size.height()), size);
  p->setPen(QColor(0, 90, 170));
  p->setBrush(QColor(255, 255, 255, 230));
  p->drawRect(box);
  p->setPen(QColor(0, 50, 110));
  p->drawText(box, Qt::AlignCenter, m.text);
}

}  // namespace needlelab::ui
