#pragma once

// The slice view's colours and the rulers' size, shared by slice_view.cpp (the scene) and
// slice_view_decorations.cpp (rulers and legends). Internal to the view.

#include <QColor>
#include <algorithm>
#include <cstddef>

namespace needlelab::ui::slice_style {

constexpr int kRulerPx = 18;  // height of the top ruler, width of the left one is 2×
constexpr double kTargetRadiusPx = 6.0;  // a target's dot, in view pixels at every zoom

/// Green (λ = 1) through yellow to red (λ <= λ_warn): tissue compression along the shaft.
inline QColor compressionColor(double lambda, double lambda_warn) {
  const double t = std::clamp((1.0 - lambda) / (1.0 - lambda_warn), 0.0, 1.0);
  return QColor::fromHsvF((1.0 - t) * 0.33, 0.9, 0.85);
}

inline QColor layerColor(std::size_t i) {
  return QColor::fromHsv(30 + 25 * static_cast<int>(i), 40, 245 - 8 * static_cast<int>(i % 2));
}

}  // namespace needlelab::ui::slice_style
