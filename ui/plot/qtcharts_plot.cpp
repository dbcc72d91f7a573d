#include <QChart>
#include <QChartView>
#include <QFileInfo>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMap>
#include <QMouseEvent>
#include <QSet>
#include <QPainter>
#include <QPdfWriter>
#include <QPen>
#include <QSvgGenerator>
#include <QGraphicsLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <limits>

#include "plot/plot.h"
#include "render_file.h"

namespace needlelab::ui {

namespace {

/// A chart view whose rubber band zooms and whose right click returns to the whole data.
class ChartView final : public QChartView {
 public:
  ChartView(QChart* chart, QWidget* parent) : QChartView(chart, parent) {
    setRubberBand(QChartView::RectangleRubberBand);
    setToolTip("Drag a rectangle to zoom, right-click to see all the data again; click a "
               "legend entry to hide or show its series");
  }
  std::function<void()> on_reset;

 protected:
  void mouseReleaseEvent(QMouseEvent* e) override {
    if (e->button() == Qt::RightButton) {
      if (on_reset) on_reset();
      e->accept();
      return;
    }
    QChartView::mouseReleaseEvent(e);
  }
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
  explicit QtChartsPlot(QWidget* parent) : chart_(new QChart), view_(new ChartView(chart_, parent)) {
    view_->setRenderHint(QPainter::Antialiasing);
    view_->on_reset = [this] { resetZoom(); };
    chart_->addAxis(x_, Qt::AlignBottom);
    chart_->addAxis(y_, Qt::AlignLeft);
    chart_->legend()->setAlignment(Qt::AlignBottom);
    // Legend entries drawn like their series: a dashed line looks dashed there too.
    chart_->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);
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
    chart_->legend()->setFont(small);
    for (QValueAxis* axis : {x_, y_}) {
      axis->setLabelsFont(small);
      axis->setTitleFont(small);
      axis->setLabelFormat("%.4g");
      QObject::connect(axis, &QValueAxis::rangeChanged, view_, [this] {
        if (!rescaling_) zoomed_ = true;  // the rubber band, not our fit
      });
    }
  }

  QWidget* widget() override { return view_; }
  void setTitle(const QString& title) override {
    if (chart_->title() != title) chart_->setTitle(title);
  }
  QString title() const override { return chart_->title(); }
  QString seriesLabel(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s ? s->name() : QString();
  }
  void setAxisTitles(const QString& x, const QString& y) override {
    x_->setTitleText(x);
    y_->setTitleText(y);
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
      for (QLegendMarker* m : chart_->legend()->markers(s)) {
        QObject::connect(m, &QLegendMarker::clicked, view_, [this, id] { clickLegend(id); });
      }
    }
    if (s->name() != label) s->setName(label);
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
      // The legend draws marks as a dot (a line with no pen would be invisible).
      for (QLegendMarker* m : chart_->legend()->markers(s)) m->setShape(QLegend::MarkerShapeCircle);
    }
    if (s->pen() != pen) s->setPen(pen);
    s->replace(points);
    const bool hidden = hidden_.contains(id);
    if (s->isVisible() == hidden) s->setVisible(!hidden);
    // An unnamed series (a whisker, a box's median) stays out of the legend; a hidden one
    // keeps its entry, dimmed, so that a click can bring it back.
    for (QLegendMarker* m : chart_->legend()->markers(s)) {
      m->setVisible(!label.isEmpty());
      QColor text = chart_->legend()->labelColor();
      text.setAlphaF(hidden ? 0.35 : 1.0);
      m->setLabelBrush(text);
    }
  }

  void finishFrame(const QStringList& keep) override {
    for (const QString& id : series_.keys()) {
      if (!keep.contains(id)) {
        QLineSeries* s = series_.take(id);
        chart_->removeSeries(s);
        delete s;
      }
    }
    rescale(false);
  }

  int seriesCount() const override { return static_cast<int>(series_.size()); }
  int pointCount(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s ? static_cast<int>(s->count()) : -1;
  }
  bool exportTo(const QString& file, QSize size, QString* error) override {
    return exportWidget(view_, file, size, error);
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
    setSeries(id, s->name(), s->points(), s->pen().style() == Qt::NoPen ? s->color() : s->pen().color(),
              styleOf(s));
    rescale(true);
  }
  bool seriesVisible(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s && s->isVisible();
  }
  QPointF xRange() const override { return {x_->min(), x_->max()}; }
  QPointF yRange() const override { return {y_->min(), y_->max()}; }

 private:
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
    if (!(x1 >= x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    rescaling_ = true;
    fit(x_, x0, x1, force, 6.0);
    fit(y_, y0, y1, force, 4.0);  // docked charts are short: few y labels, none elided
    rescaling_ = false;
  }

  static void fit(QValueAxis* axis, double lo, double hi, bool force, double intervals) {
    const double m = std::max(0.03 * (hi - lo), 1e-3 * std::max(1.0, std::abs(lo)));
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

  QChart* chart_;
  ChartView* view_;
  QValueAxis* x_ = new QValueAxis;
  QValueAxis* y_ = new QValueAxis;
  QMap<QString, QLineSeries*> series_;
  QSet<QString> hidden_;
  bool zoomed_ = false;
  bool rescaling_ = false;
};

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
