// The slice view's decorations drawn over the scene in view pixels: the rulers in mm and the
// legends (layers, compression, marks). Part of SliceView (slice_view.h).

#include <cmath>

#include <QGraphicsPathItem>
#include <QPainter>

#include "slice_view.h"
#include "slice_view_style.h"

namespace needlelab::ui {

using slice_style::compressionColor;
using slice_style::kRulerPx;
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
  return QString::number(std::abs(v) < 1e-9 ? 0.0 : v, 'f', decimals);
}

}  // namespace

void SliceView::drawRulers(QPainter* p) const {
  const QRect vp = viewport()->rect();
  const QRectF mm = visibleMm();
  QFont f = font();
  f.setPointSizeF(7.5);
  p->setFont(f);
  const QFontMetrics fm(f);
  const int left = fm.horizontalAdvance("−000.0") + 8;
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
  p->drawText(left + 4, kRulerPx - 6 + fm.height() + 2 + kRulerPx, "x [mm]");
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
  p->translate(fm.height() - 2, kRulerPx + 6 + fm.horizontalAdvance("y [mm]"));
  p->rotate(-90.0);
  p->drawText(0, 0, "y [mm]");
  p->restore();
  p->setPen(QColor(160, 160, 160));
  p->drawLine(0, kRulerPx, vp.width(), kRulerPx);
  p->drawLine(left, kRulerPx, left, vp.height());
}

void SliceView::drawLegends(QPainter* p) const {
  const QRect vp = viewport()->rect();
  QFont f = font();
  f.setPointSizeF(8);
  p->setFont(f);
  const QFontMetrics fm(f);
  // Layers, top right: swatch, name, extent.
  const std::vector<Layer>& layers = phantom_.scene.tissue.layers;
  QStringList lines;
  int w = 0;
  for (const Layer& l : layers) {
    lines << QString("%1  %2–%3 mm").arg(QString::fromStdString(l.name)).arg(l.x_start_mm).arg(l.x_end_mm);
    w = std::max(w, fm.horizontalAdvance(lines.back()));
  }
  // ... and the lines drawn over them, in their own pens.
  struct Line {
    QString text;
    QPen pen;
  };
  const Line kLines[] = {{"planned path", desired_->pen()},
                         {"tip trace", trace_->pen()},
                         {"cut rest path", rest_->pen()},
                         {"bevel turned", bevel_flips_->pen()},
                         {"near an organ at risk", warn_->pen()}};
  for (const Line& l : kLines) w = std::max(w, fm.horizontalAdvance(l.text));
  const int line_h = fm.height() + 1;
  const int rows = static_cast<int>(lines.size()) + static_cast<int>(std::size(kLines));
  const int box_w = w + 26, box_h = line_h * rows + 8;
  const QRect box(vp.width() - box_w - 8, kRulerPx + 6, box_w, box_h);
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
  // Compression colour bar, bottom left.
  const int x = fm.horizontalAdvance("−000.0") + 16, y = vp.height() - 26, bar = 140, h = 9;
  p->setPen(Qt::NoPen);
  p->setBrush(QColor(255, 255, 255, 215));
  p->drawRect(x - 4, y - fm.height() - 4, bar + 70, h + 2 * fm.height() + 6);
  for (int i = 0; i < bar; ++i) {
    const double lambda = 1.0 - (1.0 - overlay_.lambda_warn) * i / (bar - 1.0);
    p->setPen(compressionColor(lambda, overlay_.lambda_warn));
    p->drawLine(x + i, y, x + i, y + h);
  }
  p->setPen(Qt::black);
  p->drawText(x, y - 3, "needle: tissue stretch λ");
  p->drawText(x, y + h + fm.ascent() + 1, "1.0");
  p->drawText(x + bar - 30, y + h + fm.ascent() + 1, QString("≤ %1").arg(overlay_.lambda_warn));
  // Exaggeration: impossible to miss.
  if (isExaggerated()) {
    QPen frame(QColor(200, 0, 0));
    frame.setWidth(3);
    p->setPen(frame);
    p->setBrush(Qt::NoBrush);
    p->drawRect(vp.adjusted(1, 1, -2, -2));
    const QString t = QString("NOT TO SCALE: lateral distances ×%1 (Ctrl+E)").arg(exaggeration_);
    QFont b = f;
    b.setBold(true);
    p->setFont(b);
    const QFontMetrics bm(b);
    // Bottom right, clear of the rulers, the legends and the colour bar.
    const int bw = bm.horizontalAdvance(t) + 12, bh = bm.height() + 4;
    const QRect banner(vp.width() - bw - 10, vp.height() - bh - 10, bw, bh);
    p->setPen(Qt::NoPen);
    p->setBrush(QColor(200, 0, 0));
    p->drawRect(banner);
    p->setPen(Qt::white);
    p->drawText(banner, Qt::AlignCenter, t);
  }
}

}  // namespace needlelab::ui
