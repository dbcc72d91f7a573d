#pragma once

// The charts' legend, laid out by us rather than by Qt Charts: Qt's legend puts every entry
// on one row and elides the names to fit ("mechanics, true mo…" eight times), so two runs
// can read the same. Here entries flow into as many rows as they need, each name whole; the
// same layout draws the window's legend (a widget under the chart) and the exported figure's.

#include <QColor>
#include <QFont>
#include <QRectF>
#include <QString>
#include <QVector>
#include <QWidget>
#include <functional>

#include "plot/plot.h"

namespace needlelab::ui {

/// One legend entry: the series' name and how it is drawn.
struct LegendEntry {
  QString id;     ///< The series' id (a click hides or shows it).
  QString label;  ///< Its name for people, shown whole.
  QColor color;
  SeriesStyle style = SeriesStyle::kSolid;
  bool hidden = false;  ///< Drawn dimmed: the series is hidden, a click brings it back.
};

/// Where each entry goes: entries flow left to right and wrap at the width; a name wider
/// than a row wraps within its entry (at spaces), never elided.
struct LegendLayout {
  QVector<QRectF> boxes;  ///< One per entry, relative to the legend's top left.
  double height = 0.0;    ///< 0 when there are no entries.
};

/// Lays out `entries` in `width` units with `font` (sizes in the painter's units).
[[nodiscard]] LegendLayout layoutLegend(const QVector<LegendEntry>& entries, const QFont& font, double width);

/// Paints the entries at `origin` as laid out: a line (solid, dashed, dotted) or a dot in
/// the series' colour, then the name.
void paintLegend(QPainter& painter, QPointF origin, const QVector<LegendEntry>& entries,
                 const LegendLayout& layout, const QFont& font, const QColor& text);

/// The window's legend under a chart: every name whole, on as many rows as needed; a click
/// on an entry calls `on_click` with its series id; the full name is also its tooltip.
class LegendWidget final : public QWidget {
  Q_OBJECT

 public:
  explicit LegendWidget(QWidget* parent = nullptr);
  void setEntries(QVector<LegendEntry> entries);
  [[nodiscard]] const QVector<LegendEntry>& entries() const { return entries_; }
  std::function<void(const QString& id)> on_click;

  [[nodiscard]] bool hasHeightForWidth() const override { return true; }
  [[nodiscard]] int heightForWidth(int width) const override;
  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] QSize minimumSizeHint() const override;
  /// The entry at `pos` (widget coordinates), or -1.
  [[nodiscard]] int entryAt(QPointF pos) const;

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  bool event(QEvent* event) override;

 private:
  QVector<LegendEntry> entries_;
};

}  // namespace needlelab::ui
