#pragma once

#include <QColor>
#include <QPointF>
#include <QRectF>
#include <QSize>
#include <QString>
#include <QStringList>
#include <QVector>
#include <memory>

class QWidget;

namespace needlelab::ui {

/// How a series is drawn (the legend entry shows the same line or marker).
enum class SeriesStyle { kSolid, kDashed, kDotted, kMarkers };

/// Our plotting interface: the rest of the UI talks to this, never to Qt Charts, so that
/// Qt Graphs or another backend can replace it. Series are replaced whole (one call per
/// series per frame), never appended point by point.
class Plot {
 public:
  virtual ~Plot() = default;
  [[nodiscard]] virtual QWidget* widget() = 0;
  virtual void setTitle(const QString& title) = 0;
  /// Axis titles, with units, e.g. "depth x [mm]".
  virtual void setAxisTitles(const QString& x, const QString& y) = 0;
  /// Creates or replaces the series `id` (axes follow at finishFrame()). A series with an
  /// empty label is drawn but left out of the legend.
  virtual void setSeries(const QString& id, const QString& label, const QVector<QPointF>& points,
                         const QColor& color, SeriesStyle style = SeriesStyle::kSolid) = 0;
  /// Ends a frame of setSeries calls: removes every series not in `keep` and rescales the
  /// axes to the data. Re-using series between frames keeps a frame to a few milliseconds.
  virtual void finishFrame(const QStringList& keep) = 0;
  [[nodiscard]] virtual int seriesCount() const = 0;
  /// Points of series `id`, or -1 if there is none.
  [[nodiscard]] virtual int pointCount(const QString& id) const = 0;
  /// Writes PNG, SVG or PDF (by the file's suffix) at `size` pixels; false and a message
  /// naming the file on failure.
  virtual bool exportTo(const QString& file, QSize size, QString* error) = 0;

  // Interaction: a rubber band zooms into the data (the axes then stop following it), a
  // right click or resetZoom() returns to the whole data; a click on a legend entry hides or
  // shows its series.
  /// Zooms to the rectangle in data coordinates, as a rubber band over it does.
  virtual void zoomTo(const QRectF& data_rect) = 0;
  virtual void resetZoom() = 0;
  [[nodiscard]] virtual bool isZoomed() const = 0;
  /// What a click on the legend entry of series `id` does: hides or shows it.
  virtual void clickLegend(const QString& id) = 0;
  [[nodiscard]] virtual bool seriesVisible(const QString& id) const = 0;
  /// The axes' ranges, (min, max).
  [[nodiscard]] virtual QPointF xRange() const = 0;
  [[nodiscard]] virtual QPointF yRange() const = 0;
  [[nodiscard]] virtual QString title() const = 0;
  /// The legend name of series `id` ("" when it has none or does not exist).
  [[nodiscard]] virtual QString seriesLabel(const QString& id) const = 0;
};

/// The Qt Charts backend.
std::unique_ptr<Plot> makePlot(QWidget* parent = nullptr);

/// Writes a widget's rendering as PNG, SVG or PDF by suffix (the slice view uses it too).
bool exportWidget(QWidget* widget, const QString& file, QSize size, QString* error);

}  // namespace needlelab::ui
