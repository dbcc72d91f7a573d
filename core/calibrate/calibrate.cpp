#include "calibrate/calibrate.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "sim/needle_model.h"

namespace needlelab {

namespace {

// |b| at most the needle's outer diameter: the phantom's range (SceneRanges), so that every
// trial of the fit is a valid scene.
constexpr double kLogScaleBound = 4.6;    // scales within e^±4.6 ≈ 1/100 … 100
constexpr double kAlphaBound = 10.0;
constexpr double kIdentifiabilityRatio = 1e-6;  // singular value ratio of the scaled Jacobian

using Kind = FitParameter::Kind;

/// The phantom with θ applied to the fitted parameters.
Phantom applyParameters(const Phantom& base, const std::vector<FitParameter>& fit,
                        const Eigen::VectorXd& theta) {
  Phantom p = base;
  for (std::size_t i = 0; i < fit.size(); ++i) {
    const FitParameter& f = fit[i];
    switch (f.kind) {
      case Kind::kBevelOffset: p.scene.bevel.offset_mm = theta[i]; break;
      case Kind::kModulusScale:
        for (Layer& l : p.scene.tissue.layers) l.mu_pa *= std::exp(theta[i]);
        break;
      case Kind::kLayerModulusScale: p.scene.tissue.layers[f.layer].mu_pa *= std::exp(theta[i]); break;
      case Kind::kLayerAlpha: p.scene.tissue.layers[f.layer].alpha = theta[i]; break;
    }
  }
  return p;
}

/// θ of the phantom as it is (scales 1).
Eigen::VectorXd initialTheta(const Phantom& p, const std::vector<FitParameter>& fit) {
  Eigen::VectorXd t(fit.size());
  for (std::size_t i = 0; i < fit.size(); ++i) {
    switch (fit[i].kind) {
      case Kind::kBevelOffset: t[i] = p.scene.bevel.offset_mm; break;
      case Kind::kModulusScale:
      case Kind::kLayerModulusScale: t[i] = 0.0; break;
      case Kind::kLayerAlpha: t[i] = p.scene.tissue.layers[fit[i].layer].alpha; break;
    }
  }
  return t;
}

double natural(const FitParameter& f, double theta) {
  return f.kind == Kind::kModulusScale || f.kind == Kind::kLayerModulusScale ? std::exp(theta) : theta;
}

/// Simulated y (and slope) of every measurement, in data order.
struct Simulated {
  std::vector<double> y, slope;
};

Simulated simulate(const Phantom& phantom, const MeasurementSet& data) {
  const NeedleModel model(phantom.scene);
  Workspace ws = model.makeWorkspace();
  Simulated out;
  out.y.assign(data.points.size(), 0.0);
  out.slope.assign(data.points.size(), 0.0);
  // One straight insertion per (insertion, entry offset), stopping at each measured depth.
  std::map<std::pair<int, double>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    groups[{data.points[i].insertion, data.points[i].y_entry_mm}].push_back(i);
  }
  for (auto& [key, idx] : groups) {
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return data.points[a].depth_mm < data.points[b].depth_mm;
    });
    SimState state = model.initialState(key.second);
    for (std::size_t i : idx) {
      const Measurement& m = data.points[i];
      if (model.tip(state)[0] < m.depth_mm - 1e-12) {
        Inputs u = state.inputs;
        u[0] = m.depth_mm - model.lengthMm();
        const SolveReport r = model.moveTo(u, state, ws);
        if (!r.converged) {
          throw std::runtime_error("simulated insertion to " + std::to_string(m.depth_mm) +
                                   " mm did not converge: " + r.message);
        }
      }
      if (m.has_x) {
        const Eigen::Vector2d v = model.deflectionAt(state, m.x_mm - state.inputs[0]);
        out.y[i] = v[0];
        out.slope[i] = v[1];
      } else {
        const TipState t = model.tip(state);
        out.y[i] = t[1];
        out.slope[i] = t[2];
      }
    }
  }
  return out;
}

Eigen::VectorXd residualVector(const Simulated& s, const MeasurementSet& data, double w) {
  std::vector<double> r;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    r.push_back(s.y[i] - data.points[i].y_mm);
    if (data.points[i].has_slope) r.push_back(w * (s.slope[i] - data.points[i].slope));
  }
  return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

void deflectionStats(const Simulated& s, const MeasurementSet& data, double& rms, double& max) {
  double sum = 0.0;
  max = 0.0;
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const double e = s.y[i] - data.points[i].y_mm;
    sum += e * e;
    max = std::max(max, std::abs(e));
  }
  rms = std::sqrt(sum / static_cast<double>(data.points.size()));
}

}  // namespace

std::vector<FitParameter> parseFitList(const std::string& list, const Scene& scene) {
  std::vector<FitParameter> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    FitParameter f;
    f.name = item;
    auto layerIndex = [&](const std::string& name) {
      for (std::size_t i = 0; i < scene.tissue.layers.size(); ++i) {
        if (scene.tissue.layers[i].name == name) return static_cast<int>(i);
      }
      std::string names;
      for (const Layer& l : scene.tissue.layers) names += (names.empty() ? "" : ", ") + l.name;
      throw std::invalid_argument("--fit " + item + ": no layer named '" + name + "' (layers: " + names + ")");
    };
    if (item == "bevel") {
      f.kind = Kind::kBevelOffset;
      f.lower = -scene.needle.outer_diameter_mm;
      f.upper = scene.needle.outer_diameter_mm;
    } else if (item == "mu-scale") {
      f.kind = Kind::kModulusScale;
      f.lower = -kLogScaleBound;
      f.upper = kLogScaleBound;
    } else if (item.starts_with("mu:")) {
      f.kind = Kind::kLayerModulusScale;
      f.layer = layerIndex(item.substr(3));
      f.lower = -kLogScaleBound;
      f.upper = kLogScaleBound;
    } else if (item.starts_with("alpha:")) {
      f.kind = Kind::kLayerAlpha;
      f.layer = layerIndex(item.substr(6));
      f.lower = -kAlphaBound;
      f.upper = kAlphaBound;
    } else {
      throw std::invalid_argument("--fit: unknown parameter '" + item +
                                  "' (accepted: bevel, mu-scale, mu:LAYER, alpha:LAYER)");
    }
    for (const FitParameter& g : out) {
      if (g.name == f.name) throw std::invalid_argument("--fit: '" + item + "' is listed twice");
    }
    out.push_back(f);
  }
  if (out.empty()) throw std::invalid_argument("--fit: no parameter to fit");
  return out;
}

Eigen::VectorXd calibrationResiduals(const Phantom& phantom, const MeasurementSet& data,
                                     double slope_weight_mm) {
  return residualVector(simulate(phantom, data), data, slope_weight_mm);
}

CalibrationReport calibrate(const Phantom& phantom, const MeasurementSet& data,
                            const std::vector<FitParameter>& fit, const CalibrationOptions& opt) {
  CalibrationReport rep;
  const int n = static_cast<int>(fit.size());
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = fit[i].lower;
    hi[i] = fit[i].upper;
  }
  // Residuals at θ; false if a simulation failed there.
  auto eval = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
    ++rep.evaluations;
    try {
      r = residualVector(simulate(applyParameters(phantom, fit, theta), data), data, opt.slope_weight_mm);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };
  // Forward-difference Jacobian, stepping inward at a bound.
  auto jacobian = [&](const Eigen::VectorXd& theta, const Eigen::VectorXd& r, Eigen::MatrixXd& J) {
    J.resize(r.size(), n);
    for (int j = 0; j < n; ++j) {
      double h = opt.fd_step * (1.0 + std::abs(theta[j]));
      if (theta[j] + h > hi[j]) h = -h;
      Eigen::VectorXd t = theta, rj;
      t[j] += h;
      if (!eval(t, rj)) return false;
      J.col(j) = (rj - r) / h;
    }
    return true;
  };

  const Eigen::VectorXd theta0 = initialTheta(phantom, fit);
  Eigen::VectorXd theta = theta0.cwiseMax(lo).cwiseMin(hi), r;
  const Simulated before = simulate(applyParameters(phantom, fit, theta), data);  // throws
  r = residualVector(before, data, opt.slope_weight_mm);
  double cost = 0.5 * r.squaredNorm();
  double lambda = 1e-3;
  Eigen::MatrixXd J;

  // Levenberg–Marquardt: (JᵀJ + λ·diag(JᵀJ))·δ = −Jᵀr, projected onto the bounds.
  rep.stop_reason = "iteration limit";
  for (rep.iterations = 1; rep.iterations <= opt.max_iterations; ++rep.iterations) {
    if (!jacobian(theta, r, J)) {
      rep.stop_reason = "a simulation failed while differentiating";
      break;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false, done = false;
    while (!accepted) {
      Eigen::MatrixXd M = A;
      M.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = M.ldlt().solve(-g);
      const Eigen::VectorXd trial = (theta + step).cwiseMax(lo).cwiseMin(hi);
      Eigen::VectorXd rt;
      if (eval(trial, rt) && 0.5 * rt.squaredNorm() < cost) {
        const double new_cost = 0.5 * rt.squaredNorm();
        done = cost - new_cost <= opt.tolerance * cost || (trial - theta).lpNorm<Eigen::Infinity>() < 1e-10;
        theta = trial;
        r = rt;
        cost = new_cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        accepted = true;
      } else {
        lambda *= 4.0;
        if (lambda > 1e12) {
          done = true;  // no step lowers the cost: a (constrained) minimum
          break;
        }
      }
    }
    if (opt.progress && !opt.progress(rep.iterations, std::sqrt(r.squaredNorm() / r.size()))) {
      rep.cancelled = true;
      rep.stop_reason = "cancelled";
      break;
    }
    if (done) {
      rep.converged = true;
      rep.stop_reason = "converged (relative decrease of the cost below " +
                        [&] {
                          std::ostringstream s;
                          s << opt.tolerance;
                          return s.str();
                        }() + ")";
      break;
    }
  }
  rep.iterations = std::min(rep.iterations, opt.max_iterations);

  // Uncertainty: Cov ≈ σ²(JᵀJ)⁻¹ at the solution, σ² = ‖r‖²/(m − n).
  if (!rep.cancelled) jacobian(theta, r, J);
  const int m = static_cast<int>(r.size());
  const double sigma2 = m > n ? r.squaredNorm() / (m - n) : std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd col_norm = J.colwise().norm().transpose();
  Eigen::MatrixXd Js = J;
  for (int j = 0; j < n; ++j) Js.col(j) /= std::max(col_norm[j], 1e-300);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  std::vector<bool> identifiable(n, true);
  for (int j = 0; j < n; ++j) {
    if (col_norm[j] < 1e-12) identifiable[j] = false;  // the data do not depend on it
  }
  for (int k = 0; k < sv.size(); ++k) {
    if (sv[k] < kIdentifiabilityRatio * sv[0]) {
      for (int j = 0; j < n; ++j) {
        if (std::abs(svd.matrixV()(j, k)) > 0.3) identifiable[j] = false;  // in a null direction
      }
    }
  }
  // Covariance of the identifiable parameters (the others have none).
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity());
  std::vector<int> ids;
  for (int j = 0; j < n; ++j) {
    if (identifiable[j]) ids.push_back(j);
  }
  if (!ids.empty()) {
    Eigen::MatrixXd Ji(J.rows(), static_cast<Eigen::Index>(ids.size()));
    for (std::size_t k = 0; k < ids.size(); ++k) Ji.col(k) = J.col(ids[k]);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Ji.transpose() * Ji);
    if (lu.isInvertible()) {
      const Eigen::MatrixXd ci = sigma2 * lu.inverse();
      for (std::size_t a = 0; a < ids.size(); ++a) {
        for (std::size_t b = 0; b < ids.size(); ++b) cov(ids[a], ids[b]) = ci(a, b);
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    ParameterEstimate e;
    e.name = fit[j].name;
    e.unit = fit[j].kind == Kind::kBevelOffset ? "mm" : fit[j].kind == Kind::kLayerAlpha ? "1" : "x nominal";
    e.initial = natural(fit[j], theta0[j]);
    e.value = natural(fit[j], theta[j]);
    const double se_theta = std::sqrt(std::max(0.0, cov(j, j)));
    // Delta method for the log-parameterised scales: SE(s) = s·SE(ln s).
    e.std_error = fit[j].kind == Kind::kModulusScale || fit[j].kind == Kind::kLayerModulusScale
                      ? e.value * se_theta
                      : se_theta;
    e.identifiable = identifiable[j] && std::isfinite(e.std_error);
    if (!e.identifiable) {
      rep.warnings.push_back(e.name + " is not identifiable from these data (the residuals do "
                                      "not constrain it, alone or against the other parameters)");
    }
    if (theta[j] <= lo[j] + 1e-9 || theta[j] >= hi[j] - 1e-9) {
      rep.warnings.push_back(e.name + " ended at its bound");
    }
    rep.parameters.push_back(e);
  }

  // Report rows and statistics, before and after.
  rep.calibrated = applyParameters(phantom, fit, theta);
  const Simulated after = simulate(rep.calibrated, data);
  deflectionStats(before, data, rep.rms_before_mm, rep.max_before_mm);
  deflectionStats(after, data, rep.rms_after_mm, rep.max_after_mm);
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const Measurement& p = data.points[i];
    ResidualRow row;
    row.line = p.line;
    row.depth_mm = p.depth_mm;
    row.x_mm = p.has_x ? p.x_mm : p.depth_mm;
    row.measured_mm = p.y_mm;
    row.simulated_before_mm = before.y[i];
    row.simulated_after_mm = after.y[i];
    row.has_slope = p.has_slope;
    row.measured_slope = p.slope;
    row.simulated_slope_after = after.slope[i];
    rep.rows.push_back(row);
  }
  // A fit whose residual is not a finite number has not converged, whatever the iteration
  // said (the simulated deflection overflowed, or a solve failed silently).
  if (!std::isfinite(rep.rms_after_mm) || !std::isfinite(rep.max_after_mm)) {
    rep.converged = false;
    rep.stop_reason = "the residual after the fit is not a finite number (RMS " +
                      std::to_string(rep.rms_after_mm) + " mm)";
  }
  return rep;
}

}  // namespace needlelab
