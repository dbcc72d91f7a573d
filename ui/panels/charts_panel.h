#pragma once

#include <QTabWidget>
#include <memory>

#include "run_charts.h"

namespace needlelab::ui {

/// The live charts as tabs: tip, inputs, lateral error, cond(J) and the limits that acted.
class ChartsPanel : public QTabWidget {
  Q_OBJECT

 public:
  explicit ChartsPanel(QWidget* parent = nullptr);
  ~ChartsPanel() override;

  [[nodiscard]] RunCharts& charts() const { return *charts_; }

 private:
  std::unique_ptr<RunCharts> charts_;
};

}  // namespace needlelab::ui
