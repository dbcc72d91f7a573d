#include "plot/legend.h"

#include <QFontMetricsF>
#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPen>
#include <QToolTip>
#include <algorithm>
#include <cmath>

namespace needlelab::ui {

namespace {

/// The legend's proportions, in units of the font's line height.
constexpr double kSwatchEm = 1.8;   ///< Length of the line (or room for the dot) before a name.
constexpr double kGapEm = 0.35;     ///< Between the swatch and the name.
constexpr double kSpacingEm = 1.1;  ///< Between two entries of a row.
constexpr double kRowGapEm = 0.15;  ///< Between two rows.
constexpr int kMarginPx = 2;        ///< The widget's margin around the entries.

struct Metrics {
  double line, swatch, gap, spacing, row_gap;
  explicit Metrics(const QFont& font) : line(QFontMetricsF(font).height()) {
    swatch = kSwatchEm * line;
    gap = kGapEm * line;
    spacing = kSpacingEm * line;
    row_gap = kRowGapEm * line;
  }
};

}  // namespace

LegendLayout layoutLegend(const QVector<LegendEntry>& entries, const QFont& font, double width) {
  LegendLayout out;
  if (entries.isEmpty()) return out;
  const QFontMetricsF fm(font);
  const Metrics m(font);
  width = std::max(width, m.swatch + m.gap + 4.0 * m.line);  // room for a word, whatever the chart's width
  // Each entry's size: one line, or the name wrapped at spaces when it is wider than a row.
  for (const LegendEntry& e : entries) {
    const double natural = m.swatch + m.gap + fm.horizontalAdvance(e.label);
    if (natural <= width) {
      out.boxes.append(QRectF(0, 0, natural, m.line));
    } else {
      const double text_width = width - m.swatch - m.gap;
      const QRectF text = fm.boundingRect(QRectF(0, 0, text_width, 1e6), Qt::TextWordWrap, e.label);
      out.boxes.append(QRectF(0, 0, width, std::max(m.line, text.height())));
    }
  }
  // Flow into rows, each row centred.
  double y = 0.0;
  for (int first = 0; first < out.boxes.size();) {
    int last = first;
    double row_width = out.boxes[first].width(), row_height = out.boxes[first].height();
    while (last + 1 < out.boxes.size() && row_width + m.spacing + out.boxes[last + 1].width() <= width) {
      ++last;
      row_width += m.spacing + out.boxes[last].width();
      row_height = std::max(row_height, out.boxes[last].height());
    }
    double x = 0.5 * (width - row_width);
    for (int i = first; i <= last; ++i) {
      out.boxes[i].moveTo(x, y);
      x += out.boxes[i].width() + m.spacing;
    }
    y += row_height + m.row_gap;
    first = last + 1;
  }
  out.height = y - m.row_gap;
  return out;
}

void paintLegend(QPainter& painter, QPointF origin, const QVector<LegendEntry>& entries,
                 const LegendLayout& layout, const QFont& font, const QColor& text) {
  const Metrics m(font);
  painter.save();
  painter.setFont(font);
  painter.setRenderHint(QPainter::Antialiasing);
  for (int i = 0; i < entries.size() && i < layout.boxes.size(); ++i) {
    const LegendEntry& e = entries[i];
    const QRectF box = layout.boxes[i].translated(origin);
    const double alpha = e.hidden ? 0.35 : 1.0;
    QColor c = e.color;
    c.setAlphaF(alpha * c.alphaF());
    // The swatch, on the first line's middle.
    const double mid = box.top() + 0.5 * m.line;
    if (e.style == SeriesStyle::kMarkers) {
      painter.setPen(Qt::NoPen);
      painter.setBrush(c);
      const double r = 0.28 * m.line;
      painter.drawEllipse(QPointF(box.left() + 0.5 * m.swatch, mid), r, r);
    } else {
      QPen pen(c);
      pen.setWidthF(std::max(1.0, m.line / 7.0));
      pen.setCapStyle(Qt::FlatCap);
      if (e.style == SeriesStyle::kDashed) pen.setStyle(Qt::DashLine);
      if (e.style == SeriesStyle::kDotted) pen.setStyle(Qt::DotLine);
      painter.setPen(pen);
      painter.setBrush(Qt::NoBrush);
      painter.drawLine(QPointF(box.left(), mid), QPointF(box.left() + m.swatch, mid));
    }
    QColor t = text;
    t.setAlphaF(alpha * t.alphaF());
    painter.setPen(t);
    const QRectF text_box(box.left() + m.swatch + m.gap, box.top(), box.width() - m.swatch - m.gap + 1.0,
                          box.height() + 1.0);
    painter.drawText(text_box, Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, e.label);
  }
  painter.restore();
}

LegendWidget::LegendWidget(QWidget* parent) : QWidget(parent) {
  QFont small = font();
  small.setPointSizeF(8.0);
  setFont(small);
  QSizePolicy policy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  policy.setHeightForWidth(true);
  setSizePolicy(policy);
}

void LegendWidget::setEntries(QVector<LegendEntry> entries) {
  const bool same_shape = entries.size() == entries_.size() &&
                          std::equal(entries.begin(), entries.end(), entries_.begin(),
                                     [](const LegendEntry& a, const LegendEntry& b) { return a.label == b.label; });
  entries_ = std::move(entries);
  if (!same_shape) updateGeometry();
  update();
}

int LegendWidget::heightForWidth(int width) const {
  if (entries_.isEmpty()) return 0;
  const LegendLayout l = layoutLegend(entries_, font(), width - 2.0 * kMarginPx);
  return static_cast<int>(std::ceil(l.height)) + 2 * kMarginPx;
}

QSize LegendWidget::sizeHint() const {
  const int w = width() > 0 ? width() : 400;
  return {w, heightForWidth(w)};
}

QSize LegendWidget::minimumSizeHint() const { return {0, heightForWidth(width() > 0 ? width() : 400)}; }

int LegendWidget::entryAt(QPointF pos) const {
  const LegendLayout l = layoutLegend(entries_, font(), width() - 2.0 * kMarginPx);
  for (int i = 0; i < l.boxes.size(); ++i) {
    if (l.boxes[i].translated(kMarginPx, kMarginPx).contains(pos)) return i;
  }
  return -1;
}

void LegendWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  const LegendLayout l = layoutLegend(entries_, font(), width() - 2.0 * kMarginPx);
  paintLegend(p, QPointF(kMarginPx, kMarginPx), entries_, l, font(), palette().color(QPalette::WindowText));
}

void LegendWidget::mouseReleaseEvent(QMouseEvent* event) {
  const int i = entryAt(event->position());
  if (i >= 0 && event->button() == Qt::LeftButton && on_click) {
    const QString id = entries_[i].id;  // a copy: the click replaces the entries
    on_click(id);
  }
  event->accept();
}

bool LegendWidget::event(QEvent* event) {
  if (event->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(event);
    const int i = entryAt(help->pos());
    if (i >= 0) {
      QToolTip::showText(help->globalPos(),
                         entries_[i].label + (entries_[i].hidden ? tr(" (hidden: click to show)") : tr(" (click to hide)")), this);
    } else {
      QToolTip::hideText();
    }
    return true;
  }
  return QWidget::event(event);
}

}  // namespace needlelab::ui
