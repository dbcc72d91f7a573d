#include <QChart>
#include <QChartView>
#include <QFileInfo>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMap>
#include <QPainter>
#include <QPdfWriter>
#include <QPen>
#include <QSvgGenerator>
#include <QValueAxis>
#include <algorithm>
#include <filesystem>
#include <limits>

#include "plot/plot.h"

namespace needlelab::ui {

namespace {

class QtChartsPlot final : public Plot {
 public:
  explicit QtChartsPlot(QWidget* parent) : chart_(new QChart), view_(new QChartView(chart_, parent)) {
    view_->setRenderHint(QPainter::Antialiasing);
    chart_->addAxis(x_, Qt::AlignBottom);
    chart_->addAxis(y_, Qt::AlignLeft);
    chart_->legend()->setAlignment(Qt::AlignBottom);
    chart_->setMargins(QMargins(4, 4, 4, 4));
    x_->setLabelFormat("%.3g");
    y_->setLabelFormat("%.3g");
  }

  QWidget* widget() override { return view_; }
  void setTitle(const QString& title) override { chart_->setTitle(title); }
  void setAxisTitles(const QString& x, const QString& y) override {
    x_->setTitleText(x);
    y_->setTitleText(y);
  }

  void setSeries(const QString& id, const QString& label, const QVector<QPointF>& points,
                 const QColor& color, SeriesStyle style) override {
    QLineSeries* s = series_.value(id, nullptr);
    if (!s) {
      s = new QLineSeries;
      chart_->addSeries(s);
      s->attachAxis(x_);
      s->attachAxis(y_);
      series_.insert(id, s);
    }
    if (s->name() != label) s->setName(label);
    QPen pen(color);
    pen.setWidthF(2.0);
    if (style == SeriesStyle::kDashed) pen.setStyle(Qt::DashLine);
    if (style == SeriesStyle::kMarkers) {
      pen.setStyle(Qt::NoPen);
      s->setPointsVisible(true);
      s->setMarkerSize(9.0);
      s->setBrush(color);
    }
    if (s->pen() != pen) s->setPen(pen);
    s->replace(points);
    // An unnamed series (a whisker, a box's median) stays out of the legend.
    for (QLegendMarker* m : chart_->legend()->markers(s)) m->setVisible(!label.isEmpty());
  }

  void finishFrame(const QStringList& keep) override {
    for (const QString& id : series_.keys()) {
      if (!keep.contains(id)) {
        QLineSeries* s = series_.take(id);
        chart_->removeSeries(s);
        delete s;
      }
    }
    rescale();
  }

  int seriesCount() const override { return static_cast<int>(series_.size()); }
  int pointCount(const QString& id) const override {
    const QLineSeries* s = series_.value(id, nullptr);
    return s ? static_cast<int>(s->count()) : -1;
  }
  bool exportTo(const QString& file, QSize size, QString* error) override {
    return exportWidget(view_, file, size, error);
  }

 private:
  // Axes span every series with a 5 % margin (never collapsing to a point). They change only
  // when the data leave the current range or fill less than half of it: a relayout of the
  // chart is the expensive part of a frame.
  void rescale() {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const QLineSeries* s : series_) {
      for (const QPointF& p : s->points()) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
    }
    if (!(x1 >= x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    fit(x_, x0, x1);
    fit(y_, y0, y1);
  }

  static void fit(QValueAxis* axis, double lo, double hi) {
    const double m = std::max(0.05 * (hi - lo), 1e-3 * std::max(1.0, std::abs(lo)));
    const bool non_negative = lo >= 0.0;
    lo -= m;
    hi += m;
    if (non_negative) lo = std::max(lo, 0.0);  // steps and depths start at 0, not below
    const bool outside = lo < axis->min() || hi > axis->max();
    const bool loose = (hi - lo) < 0.5 * (axis->max() - axis->min());
    if (!outside && !loose) return;
    axis->setRange(lo, hi);
    axis->applyNiceNumbers();
  }

  QChart* chart_;
  QChartView* view_;
  QValueAxis* x_ = new QValueAxis;
  QValueAxis* y_ = new QValueAxis;
  QMap<QString, QLineSeries*> series_;
};

}  // namespace

std::unique_ptr<Plot> makePlot(QWidget* parent) { return std::make_unique<QtChartsPlot>(parent); }

bool exportWidget(QWidget* widget, const QString& file, QSize size, QString* error) {
  const QString suffix = QFileInfo(file).suffix().toLower();
  const QSize old = widget->size();
  widget->resize(size);
  bool ok = true;
  QString tmp = file + ".tmp." + suffix;
  if (suffix == "png") {
    QImage image(size, QImage::Format_ARGB32);
    image.fill(Qt::white);
    QPainter p(&image);
    widget->render(&p);
    p.end();
    ok = image.save(tmp, "PNG");
  } else if (suffix == "svg") {
    QSvgGenerator gen;
    gen.setFileName(tmp);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(QFileInfo(file).completeBaseName());
    QPainter p;
    ok = p.begin(&gen);
    if (ok) {
      widget->render(&p);
      p.end();
    }
  } else if (suffix == "pdf") {
    QPdfWriter pdf(tmp);
    pdf.setPageSize(QPageSize(QSizeF(size), QPageSize::Point));
    pdf.setResolution(72);
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    QPainter p;
    ok = p.begin(&pdf);
    if (ok) {
      widget->render(&p);
      p.end();
    }
  } else {
    widget->resize(old);
    if (error) *error = file + ": unknown format '" + suffix + "' (use .png, .svg or .pdf)";
    return false;
  }
  widget->resize(old);
  // Atomic: the file appears complete or not at all.
  if (ok) {
    std::error_code ec;
    std::filesystem::rename(tmp.toStdString(), file.toStdString(), ec);
    ok = !ec;
  }
  if (!ok) {
    QFile::remove(tmp);
    if (error) *error = file + ": could not be written";
  }
  return ok;
}

}  // namespace needlelab::ui
