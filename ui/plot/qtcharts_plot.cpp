#include <QChart>
#include <QCoreApplication>
#include <QChartView>
#include <QFontMetricsF>
#include <QGraphicsScene>
#include <QFileInfo>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMap>
#include <QMouseEvent>
#include <QSet>
#include <QPainter>
#include <QPdfWriter>
#include <QPalette>
#include <QPen>
#include <QSvgGenerator>
#include <QGraphicsLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <limits>

#include <QPointer>
#include <QScrollArea>
#include <QVBoxLayout>

#include "plot/legend.h"
#include "plot/plot.h"
#include "render_file.h"
#include "theme.h"

namespace needlelab::ui {

namespace {

/// A chart view whose rubber band zooms and whose right click returns to the whole data.
class ChartView final : public QChartView {
 public:
  ChartView(QChart* chart, QWidget* parent) : QChartView(chart, parent) {
    setRubberBand(QChartView::RectangleRubberBand);
    setToolTip(QCoreApplication::translate("ChartView", "Drag a rectangle to zoom, right-click to see all the "
                                                        "data again; click a legend entry to hide or show its series"));
  }
  std::function<void()> on_reset;
  std::function<void()> on_palette;  ///< The palette changed (a dark desktop, a new theme).

 protected:
  void changeEvent(QEvent* e) override {
    QChartView::changeEvent(e);
    if (e->type() == QEvent::PaletteChange && on_palette) on_palette();
  }
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (e->button() == Qt::RightButton) {
      if (on_reset) on_reset();
      e->accept();
      return;
    }
    QChartView::mouseReleaseEvent(e);
  }
};

/// The chart with its legend beneath: the legend takes the rows its names need, up to
/// kMaxLegendShare of the height (then it scrolls), so that the chart keeps the room.
class PlotBox final : public QWidget {
 public:
  static constexpr double kMaxLegendShare = 0.4;
  PlotBox(QWidget* view, LegendWidget* legend, QWidget* parent) : QWidget(parent), legend_(legend) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(view, 1);
    scroll_ = new QScrollArea(this);
    scroll_->setFrameShape(QFrame::NoFrame);
    scroll_->setWidgetResizable(true);
    scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll_->setWidget(legend);
    layout->addWidget(scroll_, 0);
    fitLegend();
  }
  /// Gives the legend the height of its rows (at most kMaxLegendShare of the box).
  void fitLegend() {
    const int width = std::max(1, this->width());
    const int wanted = legend_->heightForWidth(width);
    const int cap = std::max(legend_->fontMetrics().height() * 2, static_cast<int>(kMaxLegendShare * height()));
    scroll_->setFixedHeight(std::min(wanted, cap));  // beyond the cap the legend scrolls
    scroll_->setVisible(wanted > 0);
  }

 protected:
  void resizeEvent(QResizeEvent* e) override {
    QWidget::resizeEvent(e);
    fitLegend();
  }

 private:
  LegendWidget* legend_;
  QScrollArea* scroll_;
};

/// A tick step of 1, 2, 2.5 or 5 × 10^k near `raw`.
double niceStep(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (f * mag >= raw) return f * mag;
  }
  return 10.0 * mag;
}

class QtChartsPlot final : public Plot {
 public:
  ~QtChartsPlot() override {
    if (box_ && !box_->parent()) delete box_;
  }
  explicit QtChartsPlot(QWidget* parent)
      : chart_(new QChart), view_(new ChartView(chart_, nullptr)), legend_(new LegendWidget) {
    box_ = new PlotBox(view_, legend_, parent);
    view_->setRenderHint(QPainter::Antialiasing);
    view_->on_reset = [this] { resetZoom(); };
    view_->on_palette = [this] { applyColors(isDarkPalette(view_->palette())); };
    chart_->addAxis(x_, Qt::AlignBottom);
    chart_->addAxis(y_, Qt::AlignLeft);
    // Our legend (plot/legend.h) under the chart, not Qt's, which elides names to one row.
    chart_->legend()->hide();
    legend_->on_click = [this](const QString& id) { clickLegend(id); };
    // Docked charts are short: small margins and fonts leave the room to the data.
    chart_->setMargins(QMargins(2, 2, 2, 2));
    chart_->layout()->setContentsMargins(0, 0, 0, 0);
    chart_->setBackgroundRoundness(0);
    QFont title_font = chart_->titleFont();
    title_font.setPointSizeF(9.0);
    title_font.setBold(true);
    chart_->setTitleFont(title_font);
    QFont small = chart_->legend()->font();
    small.setPointSizeF(8.0);
    // Qt Charts' light theme as it is: what a light window shows and every file gets.
    light_ = {chart_->backgroundBrush(), chart_->plotAreaBackgroundBrush(), chart_->titleBrush(),
              x_->labelsBrush(),         x_->titleBrush(),                  x_->gridLinePen(),
              x_->linePen(),             chart_->isPlotAreaBackgroundVisible()};
    for (QValueAxis* axis : {x_, y_}) {
      axis->setLabelsFont(small);
      axis->setTitleFont(small);
      axis->setLabelFormat("%.4g");
      QObject::connect(axis, &QValueAxis::rangeChanged, view_, [this] {
        if (!rescaling_) zoomed_ = true;  // the rubber band, not our fit
      });
    }
    applyColors(isDarkPalette(view_->palette()));
  }

  QWidget* widget() override { return box_; }
  QColor backgroundColor() const override {
    const QBrush b = chart_->backgroundBrush();  // Qt's light theme: a gradient
    if (b.gradient() && !b.gradient()->stops().isEmpty()) return b.gradient()->stops().front().second;
    return b.color();
  }
  QColor axisLabelColor() const override { return x_->labelsBrush().color(); }
  void setTitle(const QString& title) override {
    if (chart_->title() != title) chart_->setTitle(title);
  }
  QString title() const override { return chart_->title(); }
  QColor seriesColor(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s ? colorOf(s) : QColor();
  }
  QString seriesLabel(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s ? s->name() : QString();
  }
  void setAxisTitles(const QString& x, const QString& y) override {
    x_->setTitleText(x);
    y_->setTitleText(y);
  }
  void setEmptyRanges(const QPointF& x, const QPointF& y) override {
    if (x == empty_x_ && y == empty_y_) return;
    empty_x_ = x;
    empty_y_ = y;
    rescale(true);
  }

  void setSeries(const QString& id, const QString& label, const QVector<QPointF>& points,
                 const QColor& color, SeriesStyle style) override {
    QLineSeries* s = series_.value(id, nullptr);
    if (!s) {
      // Attaching a series lets Qt Charts set the axes' range: not the user's zoom.
      rescaling_ = true;
      s = new QLineSeries;
      chart_->addSeries(s);
      s->attachAxis(x_);
      s->attachAxis(y_);
      rescaling_ = false;
      series_.insert(id, s);
      order_ << id;
    }
    if (s->name() != label) s->setName(label);
    given_[id] = color;
    paint(s, shownColor(color), style);
    s->replace(points);
    const bool hidden = hidden_.contains(id);
    if (s->isVisible() == hidden) s->setVisible(!hidden);
  }

  /// The series' colour as drawn: a near-black one (the "insertion clipped" marks) in the
  /// text colour on a dark chart, where black would vanish; files keep the colour given.
  QColor shownColor(const QColor& given) const {
    return dark_ && given.lightnessF() < 0.25 ? view_->palette().color(QPalette::WindowText) : given;
  }
  static void paint(QLineSeries* s, const QColor& color, SeriesStyle style) {
    QPen pen(color);
    pen.setWidthF(2.0);
    if (style == SeriesStyle::kDashed) pen.setStyle(Qt::DashLine);
    if (style == SeriesStyle::kDotted) pen.setStyle(Qt::DotLine);
    if (style == SeriesStyle::kMarkers) {
      pen.setStyle(Qt::NoPen);
      s->setPointsVisible(true);
      s->setMarkerSize(7.0);
      s->setBrush(color);
      s->setColor(color);
    }
    if (s->pen() != pen) s->setPen(pen);
  }

  void finishFrame(const QStringList& keep) override {
    for (const QString& id : series_.keys()) {
      if (!keep.contains(id)) {
        QLineSeries* s = series_.take(id);
        given_.remove(id);
        chart_->removeSeries(s);
        delete s;
        order_.removeAll(id);
      }
    }
    rescale(false);
    refreshLegend();
  }

  int seriesCount() const override { return static_cast<int>(series_.size()); }
  int pointCount(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s ? static_cast<int>(s->count()) : -1;
  }
  bool exportTo(const QString& file, QSize size, QString* error) override {
    // The chart and its legend as the window draws them (its fonts), at `size` pixels.
    RenderOptions options;
    options.title = QFileInfo(file).completeBaseName();
    const QRectF old_geometry = chart_->geometry();
    const bool ok = inLightColors([&] { return paintFile(file, size, visibleEntries(), legend_->font(), true, options, error); });
    layOut(old_geometry);
    return ok;
  }
  bool exportFigure(const QString& file, const FigureOptions& options, QString* error) override;
  QStringList legendLabels() const override {
    QStringList out;
    for (const LegendEntry& e : legend_->entries()) out << e.label;
    return out;
  }

  void zoomTo(const QRectF& r) override {
    x_->setRange(r.left(), r.right());
    y_->setRange(std::min(r.top(), r.bottom()), std::max(r.top(), r.bottom()));
    zoomed_ = true;
  }
  void resetZoom() override {
    zoomed_ = false;
    rescale(true);
  }
  bool isZoomed() const override { return zoomed_; }
  void clickLegend(const QString& id) override {
    QLineSeries* s = series_.value(id, nullptr);
    if (!s) return;
    if (hidden_.contains(id)) {
      hidden_.remove(id);
    } else {
      hidden_.insert(id);
    }
    setSeries(id, s->name(), s->points(), given_.value(id, colorOf(s)), styleOf(s));
    rescale(true);
    refreshLegend();
  }
  bool seriesVisible(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s && s->isVisible();
  }
  QPointF xRange() const override { return {x_->min(), x_->max()}; }
  QPointF yRange() const override { return {y_->min(), y_->max()}; }

 private:
  static QColor colorOf(const QLineSeries* s) { return s->pen().style() == Qt::NoPen ? s->color() : s->pen().color(); }
  static SeriesStyle styleOf(const QLineSeries* s) {
    if (s->pen().style() == Qt::NoPen) return SeriesStyle::kMarkers;
    if (s->pen().style() == Qt::DashLine) return SeriesStyle::kDashed;
    if (s->pen().style() == Qt::DotLine) return SeriesStyle::kDotted;
    return SeriesStyle::kSolid;
  }

  // Axes span the visible series with a small margin, on round ticks (never collapsing to
  // a point, never running far past the data). They change only when the data leave the
  // current range or fill less than half of it (`force`: always): a relayout of the chart is
  // the expensive part of a frame. A zoomed chart keeps the user's ranges.
  void rescale(bool force) {
    if (zoomed_) return;
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const QLineSeries* s : series_) {
      if (!s->isVisible()) continue;
      for (const QPointF& p : s->points()) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
    }
    // No point shown: the empty ranges. Data of no width in an axis: the empty range's
    // width, moved to hold them.
    const bool empty = !(x1 >= x0);
    if (empty) x0 = empty_x_.x(), x1 = empty_x_.y(), y0 = empty_y_.x(), y1 = empty_y_.y();
    widen(x0, x1, empty_x_);
    widen(y0, y1, empty_y_);
    rescaling_ = true;
    fit(x_, x0, x1, force, 6.0, !empty);
    fit(y_, y0, y1, force, 4.0, !empty);  // docked charts are short: few y labels, none elided
    rescaling_ = false;
  }

  /// [lo, hi] of (almost) no width becomes as wide as `empty` and holds the data: `empty`
  /// itself when it holds them, else shifted.
  static void widen(double& lo, double& hi, const QPointF& empty) {
    if (hi - lo > 1e-9 * std::max(1.0, std::abs(lo))) return;
    const double w = empty.y() - empty.x();
    if (lo >= empty.x() && hi <= empty.y()) {
      lo = empty.x(), hi = empty.y();
    } else if (lo < empty.x()) {
      hi = lo + w;
    } else {
      lo = hi - w;
    }
  }

  /// Sets the axis to [lo, hi] (with a small margin around data, `margin`) on round ticks.
  static void fit(QValueAxis* axis, double lo, double hi, bool force, double intervals, bool margin) {
    const double m = margin ? std::max(0.03 * (hi - lo), 1e-3 * std::max(1.0, std::abs(lo))) : 0.0;
    const bool non_negative = lo >= 0.0;
    const double data_lo = lo, data_hi = hi;
    lo -= m;
    hi += m;
    if (non_negative) lo = std::max(lo, 0.0);  // steps and depths start at 0, not below
    const bool outside = data_lo < axis->min() || data_hi > axis->max();
    const bool loose = (hi - lo) < 0.5 * (axis->max() - axis->min());
    if (!force && !outside && !loose) return;
    // Round ticks: about `intervals` intervals of 1, 2, 2.5 or 5 × 10^k, the range a whole
    // number of them.
    const double step = niceStep((hi - lo) / intervals);
    const double a = std::floor(lo / step + 1e-9) * step, b = std::ceil(hi / step - 1e-9) * step;
    axis->setRange(a, b);
    axis->setTickCount(std::clamp(static_cast<int>(std::lround((b - a) / step)) + 1, 2, 12));
  }

  /// Paints the chart at the top of `canvas` and its legend's rows (`legend`, in `font`)
  /// beneath it, into `file`. The chart's scene is rendered directly, at the chart's own
  /// geometry set for the figure (synchronously laid out, unlike a hidden view in a layout,
  /// which keeps its size until shown); the caller puts it back with layOut().
  bool paintFile(const QString& file, QSize canvas, const QVector<LegendEntry>& legend, const QFont& font,
                 bool background, const RenderOptions& options, QString* error);
  /// The named series, in the order they were added, as legend entries.
  QVector<LegendEntry> entries() const {
    QVector<LegendEntry> out;
    for (const QString& id : order_) {
      const QLineSeries* s = series_.value(id, nullptr);
      if (!s || s->name().isEmpty()) continue;  // a whisker, a box's median: no entry
      out.append({id, s->name(), colorOf(s), styleOf(s), hidden_.contains(id)});
    }
    return out;
  }
  /// Sets the chart's geometry and lays it out now, twice: the axes' titles are elided
  /// against the plot area of the pass before.
  void layOut(const QRectF& geometry) {
    chart_->setGeometry(geometry);
    if (QGraphicsLayout* l = chart_->layout()) {
      l->invalidate();
      l->activate();
    }
  }
  /// The entries of the series drawn, for a file: it names no curve it does not show, and
  /// gives each its colour as set (files are light whatever the window's theme).
  QVector<LegendEntry> visibleEntries() const {
    QVector<LegendEntry> out;
    for (LegendEntry e : entries()) {
      e.color = given_.value(e.id, e.color);
      if (!e.hidden) out.append(e);
    }
    return out;
  }
  void refreshLegend() {
    legend_->setEntries(entries());
    box_->fitLegend();
  }

  /// The chart's colours: Qt Charts' light theme, or dark ones on the window's dark palette
  /// (its window colour behind, its text colour for titles and labels, grey grid lines).
  void applyColors(bool dark, bool refresh_legend = true) {
    dark_ = dark;
    Colors c = light_;
    if (dark) {
      const QPalette pal = view_->palette();
      const QColor text = pal.color(QPalette::WindowText);
      c.background = pal.color(QPalette::Window);
      c.plot_area = pal.color(QPalette::Base);
      c.plot_area_visible = true;
      c.title = c.labels = c.axis_title = text;
      c.grid = QPen(QColor(90, 90, 90), light_.grid.widthF());
      c.axis_line = QPen(QColor(150, 150, 150), light_.axis_line.widthF());
    }
    chart_->setBackgroundBrush(c.background);
    chart_->setPlotAreaBackgroundBrush(c.plot_area);
    chart_->setPlotAreaBackgroundVisible(c.plot_area_visible);
    chart_->setTitleBrush(c.title);
    for (QValueAxis* axis : {x_, y_}) {
      axis->setLabelsBrush(c.labels);
      axis->setTitleBrush(c.axis_title);
      axis->setGridLinePen(c.grid);
      axis->setLinePen(c.axis_line);
    }
    for (auto it = series_.cbegin(); it != series_.cend(); ++it) {
      paint(it.value(), shownColor(given_.value(it.key(), colorOf(it.value()))), styleOf(it.value()));
    }
    if (refresh_legend) refreshLegend();  // not for a file's time: its legend is drawn from the series
  }
  /// Files are paper figures: light whatever the window's theme, for the time of `write`.
  template <class F>
  bool inLightColors(F write) {
    const bool dark = dark_;
    if (dark) applyColors(false, false);
    const bool ok = write();
    if (dark) applyColors(true, false);
    return ok;
  }
  struct Colors {
    QBrush background, plot_area, title, labels, axis_title;
    QPen grid, axis_line;
    bool plot_area_visible = false;
  };

  QChart* chart_;
  ChartView* view_;
  Colors light_;
  bool dark_ = false;
  LegendWidget* legend_;
  QPointer<PlotBox> box_;  ///< Owned by the window's layout once placed there, else by us.
  QStringList order_;
  QValueAxis* x_ = new QValueAxis;
  QValueAxis* y_ = new QValueAxis;
  QMap<QString, QLineSeries*> series_;
  QHash<QString, QColor> given_;  ///< Each series' colour as set (shownColor draws it).
  QSet<QString> hidden_;
  QPointF empty_x_{0.0, 100.0}, empty_y_{-10.0, 10.0};  ///< setEmptyRanges()
  bool zoomed_ = false;
  bool rescaling_ = false;
};

bool QtChartsPlot::exportFigure(const QString& file, const FigureOptions& options, QString* error) {
  if (const QString why = options.problem(); !why.isEmpty()) {
    if (error) *error = file + ": " + why;
    return false;
  }
  const QSize canvas = options.units();
  const double unit_per_pt = FigureOptions::kFigureUnitsPerInch / 72.0;
  // Type in figure units (pixel sizes: the chart lays out and paints with the same sizes on
  // every device).
  QFont text = chart_->titleFont();
  text.setBold(false);
  text.setPixelSize(std::max(1, static_cast<int>(std::lround(options.font_pt * unit_per_pt))));
  QFont title = text;
  title.setBold(true);
  title.setPixelSize(std::max(1, static_cast<int>(std::lround(1.1 * options.font_pt * unit_per_pt))));
  // The legend under the chart: its rows, each name whole; the chart keeps 2/3 at least.
  const QVector<LegendEntry> legend = options.legend ? visibleEntries() : QVector<LegendEntry>{};
  const double margin = 0.5 * QFontMetricsF(text).height();
  const LegendLayout layout = layoutLegend(legend, text, canvas.width() - 2.0 * margin);
  const int legend_height = legend.isEmpty() ? 0 : static_cast<int>(std::ceil(layout.height + 2.0 * margin));
  if (canvas.height() - legend_height < 2 * canvas.height() / 3) {
    if (error) {
      *error = file + QCoreApplication::translate("QtChartsPlot",
                                                  ": the legend's %1 entries need %2 of the figure's %3 mm height; "
                                                  "make the figure taller, the type smaller, or leave the legend out")
                          .arg(legend.size())
                          .arg(QString::number(legend_height / FigureOptions::kFigureUnitsPerInch * 25.4, 'f', 0))
                          .arg(QString::number(canvas.height() / FigureOptions::kFigureUnitsPerInch * 25.4, 'f', 0));
    }
    return false;
  }
  // The chart as the figure wants it; everything restored afterwards.
  const QFont old_title = chart_->titleFont(), old_labels = x_->labelsFont(), old_axis_titles = x_->titleFont();
  const QMargins old_margins = chart_->margins();
  const bool old_background = chart_->isBackgroundVisible();
  chart_->setTitleFont(title);
  for (QValueAxis* axis : {x_, y_}) {
    axis->setLabelsFont(text);
    axis->setTitleFont(text);
  }
  chart_->setMargins(QMargins(4, 4, 8, 4));
  chart_->setBackgroundVisible(options.background);
  RenderOptions render;
  render.png_pixel_ratio = options.dpi / FigureOptions::kFigureUnitsPerInch;
  render.png_dpi = options.dpi;
  render.png_background = options.background;
  render.svg_resolution = static_cast<int>(FigureOptions::kFigureUnitsPerInch);
  render.pdf_resolution = FigureOptions::kFigureUnitsPerInch;
  render.title = QFileInfo(file).completeBaseName();
  const QRectF old_geometry = chart_->geometry();
  const bool ok = inLightColors([&] { return paintFile(file, canvas, legend, text, options.background, render, error); });
  chart_->setTitleFont(old_title);
  for (QValueAxis* axis : {x_, y_}) {
    axis->setLabelsFont(old_labels);
    axis->setTitleFont(old_axis_titles);
  }
  chart_->setMargins(old_margins);
  chart_->setBackgroundVisible(old_background);
  layOut(old_geometry);  // after the fonts and margins: laid out as the window had it
  return ok;
}

bool QtChartsPlot::paintFile(const QString& file, QSize canvas, const QVector<LegendEntry>& legend,
                             const QFont& font, bool background, const RenderOptions& options, QString* error) {
  const double margin = 0.5 * QFontMetricsF(font).height();
  const LegendLayout layout = layoutLegend(legend, font, canvas.width() - 2.0 * margin);
  const int legend_height = legend.isEmpty() ? 0 : static_cast<int>(std::ceil(layout.height + 2.0 * margin));
  const QRectF chart_rect(0, 0, canvas.width(), canvas.height() - legend_height);
  layOut(chart_rect);
  const bool ok = renderToFile(
      file, canvas,
      [&](QPainter& p) {
        if (background) p.fillRect(QRect(QPoint(0, 0), canvas), Qt::white);
        chart_->scene()->render(&p, chart_rect, chart_rect);
        paintLegend(p, QPointF(margin, chart_rect.height() + margin), legend, layout, font, Qt::black);
      },
      error, options);
  return ok;
}

}  // namespace

std::unique_ptr<Plot> makePlot(QWidget* parent) { return std::make_unique<QtChartsPlot>(parent); }

bool exportWidget(QWidget* widget, const QString& file, QSize size, QString* error) {
  const QSize old = widget->size();
  widget->resize(size);
  RenderOptions options;
  options.title = QFileInfo(file).completeBaseName();
  const bool ok = renderToFile(file, size, [&](QPainter& p) { widget->render(&p); }, error, options);
  widget->resize(old);
  return ok;
}

}  // namespace needlelab::ui
