#include "campaign_plots.h"

#include <QCoreApplication>
#include <QDir>
#include <algorithm>
#include <cmath>

#include "gui_main.h"
#include "plot/plot.h"
#include "run_charts.h"

namespace needlelab::ui {

namespace {

/// The campaign charts' words, translated as the window speaks.
struct CampaignPlotsText {
  Q_DECLARE_TR_FUNCTIONS(CampaignPlots)
};

double valueOf(const SampleRow& r, CampaignQuantity q) {
  switch (q) {
    case CampaignQuantity::kPassDistance: return r.pass_distance_mm;
    case CampaignQuantity::kBaseEffort: return r.p_base;
    case CampaignQuantity::kTemplateEffort: return r.p_template;
  }
  return 0.0;
}

/// The controllers of the result, in the order they first appear.
QStringList controllersOf(const MonteCarloResult& result) {
  QStringList out;
  for (const SampleRow& r : result.rows) {
    const QString c = QString::fromStdString(r.controller);
    if (!out.contains(c)) out << c;
  }
  return out;
}

}  // namespace

void showCampaignBoxes(Plot& plot, const MonteCarloResult& result, Task task, CampaignQuantity q) {
  const QString what = q == CampaignQuantity::kPassDistance ? CampaignPlotsText::tr("pass distance [mm]")
                        : q == CampaignQuantity::kBaseEffort ? CampaignPlotsText::tr("base effort P [% of depth]")
                                                             : CampaignPlotsText::tr("template effort P [% of depth]");
  plot.setTitle(CampaignPlotsText::tr("%1 per controller, %2 (all targets, %3 sample runs)")
                    .arg(what.section(" [", 0, 0), taskName(task))
                    .arg(std::count_if(result.rows.begin(), result.rows.end(),
                                       [task](const SampleRow& r) { return r.task == task; })));
  plot.setAxisTitles(CampaignPlotsText::tr("controller (1, 2, … as in the legend)"), what);
  QStringList keep;
  const QStringList controllers = controllersOf(result);
  for (int i = 0; i < controllers.size(); ++i) {
    std::vector<double> v;
    for (const SampleRow& r : result.rows) {
      if (r.task == task && QString::fromStdString(r.controller) == controllers[i]) v.push_back(valueOf(r, q));
    }
    if (v.empty()) continue;
    const double x = i + 1.0, w = 0.3;
    const double p05 = quantile(v, 0.05), q1 = quantile(v, 0.25), med = quantile(v, 0.5),
                 q3 = quantile(v, 0.75), p95 = quantile(v, 0.95);
    const QColor c = RunCharts::color(i);
    const QString id = QString::number(i);
    plot.setSeries("box" + id, QString("%1: %2").arg(i + 1).arg(controllers[i]),
                   {{x - w, q1}, {x + w, q1}, {x + w, q3}, {x - w, q3}, {x - w, q1}}, c);
    plot.setSeries("median" + id, {}, {{x - w, med}, {x + w, med}}, c.darker(150));
    plot.setSeries("low" + id, {}, {{x, q1}, {x, p05}, {x - w / 2, p05}, {x + w / 2, p05}}, c);
    plot.setSeries("high" + id, {}, {{x, q3}, {x, p95}, {x - w / 2, p95}, {x + w / 2, p95}}, c);
    keep << "box" + id << "median" + id << "low" + id << "high" + id;
  }
  plot.finishFrame(keep);
}

void showPassDistanceHistogram(Plot& plot, const MonteCarloResult& result, int target, Task task) {
  plot.setTitle(CampaignPlotsText::tr("Pass distance, target %1, %2").arg(target).arg(taskName(task)));
  plot.setAxisTitles(CampaignPlotsText::tr("pass distance to the target [mm]"), CampaignPlotsText::tr("sample runs"));
  const QStringList controllers = controllersOf(result);
  double top = 0.0;
  for (const SampleRow& r : result.rows) {
    if (r.target == target && r.task == task) top = std::max(top, r.pass_distance_mm);
  }
  const int bins = 20;
  const double width = std::max(top, 1e-3) / bins;
  QStringList keep;
  for (int i = 0; i < controllers.size(); ++i) {
    std::vector<int> count(bins, 0);
    for (const SampleRow& r : result.rows) {
      if (r.target != target || r.task != task || QString::fromStdString(r.controller) != controllers[i]) continue;
      ++count[std::min(bins - 1, static_cast<int>(r.pass_distance_mm / width))];
    }
    QVector<QPointF> steps{{0.0, 0.0}};
    for (int b = 0; b < bins; ++b) {
      steps.append({b * width, static_cast<double>(count[b])});
      steps.append({(b + 1) * width, static_cast<double>(count[b])});
    }
    steps.append({bins * width, 0.0});
    const QString id = "hist" + QString::number(i);
    plot.setSeries(id, controllers[i], steps, RunCharts::color(i));
    keep << id;
  }
  plot.finishFrame(keep);
}

bool renderCampaignPlots(const MonteCarloResult& result, const MonteCarloSpec& spec,
                         const std::string& dir, std::string* error) {
  const auto app = headlessApplication();
  const QString plots = QDir(QString::fromStdString(dir)).filePath("plots");
  if (!QDir().mkpath(plots)) {
    if (error) *error = plots.toStdString() + ": cannot create directory";
    return false;
  }
  auto save = [&](Plot& plot, const QString& stem) {
    for (const char* ext : {"png", "svg"}) {
      QString err;
      if (!plot.exportTo(QDir(plots).filePath(stem + "." + ext), QSize(900, 600), &err)) {
        if (error) *error = err.toStdString();
        return false;
      }
    }
    return true;
  };
  for (Task task : spec.study.tasks) {
    const std::pair<CampaignQuantity, const char*> boxes[] = {
        {CampaignQuantity::kPassDistance, "pass_distance"},
        {CampaignQuantity::kBaseEffort, "p_base"},
        {CampaignQuantity::kTemplateEffort, "p_template"}};
    for (const auto& [q, name] : boxes) {
      auto plot = makePlot();
      showCampaignBoxes(*plot, result, task, q);
      if (!save(*plot, QString("%1_%2").arg(name, taskName(task)))) return false;
    }
    for (const TargetPlan& p : result.plans) {
      auto plot = makePlot();
      showPassDistanceHistogram(*plot, result, p.target.id, task);
      if (!save(*plot, QString("pass_distance_hist_%1_%2").arg(p.target.id).arg(taskName(task)))) return false;
    }
  }
  return true;
}

}  // namespace needlelab::ui
