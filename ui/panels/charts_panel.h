#pragma once

#include <QTabWidget>
#include <memory>

class QLabel;

#include "run_charts.h"

namespace needlelab::ui {

/// The live charts as tabs: tip, inputs, lateral error, cond(J) and the limits that acted.
class ChartsPanel : public QTabWidget {
  Q_OBJECT

 public:
  explicit ChartsPanel(QWidget* parent = nullptr);
  ~ChartsPanel() override;

  [[nodiscard]] RunCharts& charts() const { return *charts_; }
  /// A note beside the tabs (`text`, with `details` as its tooltip); hidden when empty. The
  /// window says here which overlaid kept runs were made with another phantom, and how.
  void setNote(const QString& text, const QString& details);
  [[nodiscard]] QString note() const;
  [[nodiscard]] QString noteDetails() const;

 private:
  std::unique_ptr<RunCharts> charts_;
  QLabel* note_ = nullptr;
};

}  // namespace needlelab::ui
