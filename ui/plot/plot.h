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

/// A figure for a paper or a slide: its size on paper (mm) or in pixels, its resolution, its
/// type size, with or without the legend and the white background. A figure is laid out in
/// units of 1/kFigureUnitsPerInch inch, so that a size in mm, a type size in points and a
/// line width keep their physical size whatever the DPI: the DPI only sets how many pixels a
/// PNG has (an SVG and a PDF carry the physical size).
struct FigureOptions {
  enum class Unit { kPixels, kMillimetres };
  QSizeF size{900, 600};            ///< In `unit`.
  Unit unit = Unit::kPixels;
  double dpi = 96.0;                ///< Pixels per inch: of a PNG, and of a size given in pixels.
  double font_pt = 8.0;             ///< Axis labels, axis titles and legend; the title is 1.1×, bold.
  bool legend = true;               ///< Every entry whole, under the chart, on as many rows as needed.
  bool background = true;           ///< White behind the chart; false: transparent (PNG, SVG).
  static constexpr double kFigureUnitsPerInch = 144.0;  ///< Half points: series lines (2 units) 1 pt.
  static constexpr double kMinFontPt = 4.0, kMaxFontPt = 36.0;
  static constexpr double kMinDpi = 36.0, kMaxDpi = 1200.0;
  static constexpr double kMaxSideMm = 1000.0;
  static constexpr int kMaxPngSidePx = 16384;
  static constexpr double kMaxPngPixels = 1.5e8;
  /// The figure the export dialogs suggest first: 180 × 120 mm (a two-column figure) at
  /// 300 DPI with 8 pt type.
  [[nodiscard]] static FigureOptions paperFigure();
  /// The figure's width and height in inches.
  [[nodiscard]] QSizeF inches() const;
  /// The figure's layout size in figure units (1/kFigureUnitsPerInch inch).
  [[nodiscard]] QSize units() const;
  /// The pixels of a PNG of this figure.
  [[nodiscard]] QSize pngPixels() const;
  /// "" when the options can make a figure, else why not ("font size 50 pt: must be in 4–36").
  [[nodiscard]] QString problem() const;
};

/// Parses a size "180x120mm", "7x5in" or "900x600" (pixels, "px" optional) into `options`;
/// false with the reason in `error`.
bool parseFigureSize(const QString& text, FigureOptions* options, QString* error);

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
  /// The axes' ranges, (min, max), while no visible series has a point (before a run, every
  /// series hidden), and around data that span no width in an axis (a single point, a
  /// straight plan): what the chart would plot, never a default 0…1.
  virtual void setEmptyRanges(const QPointF& x, const QPointF& y) = 0;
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
  /// Writes the chart as a figure (by the file's suffix: PNG, SVG or PDF) laid out as
  /// `options` say; the window's chart is left as it was. False with the reason on failure.
  virtual bool exportFigure(const QString& file, const FigureOptions& options, QString* error) = 0;
  /// The legend's entries, in order, with their names whole (the window draws them so).
  [[nodiscard]] virtual QStringList legendLabels() const = 0;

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
  /// The colour series `id` is drawn in (invalid when there is no such series).
  [[nodiscard]] virtual QColor seriesColor(const QString& id) const = 0;
  /// The colour behind the chart, and of its axes' labels, as the window shows them: dark
  /// and light on a dark palette (ui/theme.h), never in a file.
  [[nodiscard]] virtual QColor backgroundColor() const = 0;
  [[nodiscard]] virtual QColor axisLabelColor() const = 0;
  /// The legend name of series `id` ("" when it has none or does not exist).
  [[nodiscard]] virtual QString seriesLabel(const QString& id) const = 0;
};

/// The Qt Charts backend.
std::unique_ptr<Plot> makePlot(QWidget* parent = nullptr);

/// Writes a widget's rendering as PNG, SVG or PDF by suffix (the slice view uses it too).
bool exportWidget(QWidget* widget, const QString& file, QSize size, QString* error);

}  // namespace needlelab::ui
