#include "calibrate/calibrate.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "io/numbers.h"
#include "sim/needle_model.h"

namespace needlelab {

namespace {

// |b| at most the needle's outer diameter: the phantom's range (SceneRanges), so that every
// trial of the fit is a valid scene.
constexpr double kLogScaleBound = 4.6;    // scales within e^±4.6 ≈ 1/100 … 100
constexpr double kAlphaBound = 10.0;
constexpr double kIdentifiabilityRatio = 1e-6;  // singular value ratio of the scaled Jacobian
constexpr double kParameterTolerance = 1e-10;   // Ceres stops when a step changes θ by less (relative)
// A fit that made no step stands at a minimum only if a Gauss–Newton step from there would
// remove at most this fraction of the (loss-weighted) squared residual; Ceres stops at a
// relative cost change of 1e-10 (CalibrationOptions::tolerance), so a minimum it found is
// far below this, and a start it could not leave while the linearised model promises more
// is not a fit.
constexpr double kNoStepDecreaseFraction = 1e-6;
// Residuals of at most this RMS are fitted already: 0.1 µm, three orders below what images
// of a needle resolve (about 0.1 mm). A start there needs no step, and a loss may round them
// away (Cauchy at S = 1000 mm resolves residuals down to √ε·S ≈ 1e-5 mm).
constexpr double kNegligibleResidualMm = 1e-4;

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

CalibrationLoss parseCalibrationLoss(const std::string& text) {
  CalibrationLoss loss;
  if (text == "squared") return loss;
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if ((kind != "huber" && kind != "cauchy") || colon == std::string::npos) {
    throw std::invalid_argument("'" + text + "' is not squared, huber:S or cauchy:S (S in mm)");
  }
  const std::optional<double> scale = parseDecimal(text.substr(colon + 1));
  if (!scale || *scale <= 0.0) {
    throw std::invalid_argument("'" + text + "': the scale S must be a number of mm above 0");
  }
  if (*scale < kMinLossScaleMm || *scale > kMaxLossScaleMm) {
    throw std::invalid_argument(
        "'" + text + "': the scale S must lie in [" + shortestDecimal(kMinLossScaleMm) + ", " +
        shortestDecimal(kMaxLossScaleMm) +
        "] mm (residuals are deflections of a few mm: below 1 µm every one is an outlier and the "
        "fit cannot move, above 1 m the loss is least squares, use squared)");
  }
  loss.kind = kind == "huber" ? CalibrationLoss::Kind::kHuber : CalibrationLoss::Kind::kCauchy;
  loss.scale_mm = *scale;
  return loss;
}

std::string calibrationLossName(const CalibrationLoss& loss) {
  if (loss.kind == CalibrationLoss::Kind::kSquared) return "squared";
  // The shortest text that reads back as the same double ("0.2", "0.1234567").
  char digits[32];
  const auto end = std::to_chars(digits, digits + sizeof digits, loss.scale_mm).ptr;
  return (loss.kind == CalibrationLoss::Kind::kHuber ? "huber:" : "cauchy:") + std::string(digits, end);
}

namespace {

/// The whole data set simulated at θ, with the forward-difference Jacobian when asked: every
/// measurement's residual block reads its rows from here, so that one Ceres evaluation of all
/// blocks at one θ simulates the insertions once (n + 1 times with the Jacobian).
class SharedSimulation {
 public:
  SharedSimulation(const Phantom& phantom, const MeasurementSet& data, const std::vector<FitParameter>& fit,
                   const CalibrationOptions& opt, int& evaluations)
      : phantom_(phantom), data_(data), fit_(fit), opt_(opt), evaluations_(evaluations) {}

  /// Residuals (and, when `jacobian` is given, J pointed to) at θ; nullptr if a simulation
  /// failed there. Both stay valid until the next call at another θ: each block reads its own
  /// rows in place (a copy of J per block would make one evaluation quadratic in the rows).
  const Eigen::VectorXd* residuals(const double* theta, const Eigen::MatrixXd** jacobian) {
    const Eigen::Map<const Eigen::VectorXd> t(theta, static_cast<Eigen::Index>(fit_.size()));
    if (!has_theta_ || t != theta_) {
      theta_ = t;
      has_theta_ = true;
      has_r_ = eval(theta_, r_);
      has_j_ = false;
    }
    if (!has_r_) return nullptr;
    if (jacobian) {
      if (!has_j_) has_j_ = differentiate(theta_, r_, j_);
      if (!has_j_) return nullptr;
      *jacobian = &j_;
    }
    return &r_;
  }

 private:
  /// Forward differences, stepping inward at a bound (every trial is a valid scene).
  bool differentiate(const Eigen::VectorXd& theta, const Eigen::VectorXd& r, Eigen::MatrixXd& J) {
    const int n = static_cast<int>(fit_.size());
    J.resize(r.size(), n);
    for (int j = 0; j < n; ++j) {
      double h = opt_.fd_step * (1.0 + std::abs(theta[j]));
      if (theta[j] + h > fit_[j].upper) h = -h;
      Eigen::VectorXd t = theta, rj;
      t[j] += h;
      if (!eval(t, rj)) return false;
      J.col(j) = (rj - r) / h;
    }
    return true;
  }

  bool eval(const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
    ++evaluations_;
    try {
      r = residualVector(simulate(applyParameters(phantom_, fit_, theta), data_), data_, opt_.slope_weight_mm);
      return r.allFinite();
    } catch (const std::exception&) {
      return false;
    }
  }

  const Phantom& phantom_;
  const MeasurementSet& data_;
  const std::vector<FitParameter>& fit_;
  const CalibrationOptions& opt_;
  int& evaluations_;
  Eigen::VectorXd theta_, r_;
  Eigen::MatrixXd j_;
  bool has_theta_ = false, has_r_ = false, has_j_ = false;
};

/// One measurement's residuals (its deflection, and its weighted slope when measured): rows
/// [first, first + count) of the data set's residual vector.
class MeasurementCost final : public ceres::CostFunction {
 public:
  MeasurementCost(SharedSimulation& sim, int first, int count, int parameters) : sim_(sim), first_(first) {
    set_num_residuals(count);
    mutable_parameter_block_sizes()->push_back(parameters);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const bool want_j = jacobians != nullptr && jacobians[0] != nullptr;
    const Eigen::MatrixXd* J = nullptr;
    const Eigen::VectorXd* r = sim_.residuals(parameters[0], want_j ? &J : nullptr);
    if (!r) return false;
    const int m = num_residuals();
    for (int k = 0; k < m; ++k) residuals[k] = (*r)[first_ + k];
    if (want_j) {
      const auto n = static_cast<int>(J->cols());
      for (int k = 0; k < m; ++k) {
        for (int j = 0; j < n; ++j) jacobians[0][k * n + j] = (*J)(first_ + k, j);  // row-major
      }
    }
    return true;
  }

 private:
  SharedSimulation& sim_;
  int first_;
};

ceres::LossFunction* makeLoss(const CalibrationLoss& loss) {
  switch (loss.kind) {
    case CalibrationLoss::Kind::kSquared: return nullptr;
    case CalibrationLoss::Kind::kHuber: return new ceres::HuberLoss(loss.scale_mm);
    case CalibrationLoss::Kind::kCauchy: return new ceres::CauchyLoss(loss.scale_mm);
  }
  return nullptr;
}

/// The fraction of the loss-weighted squared residual that one Gauss–Newton step from θ would
/// remove, over the parameters that their bound does not hold: 0 at a minimum. The weights
/// are the loss's ρ'(‖r_i‖²) per measurement (1 for squared), the first-order IRLS weights:
/// the cost's gradient is Jᵀ·diag(ρ')·r.
double gaussNewtonDecreaseFraction(const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                                   const MeasurementSet& data, const CalibrationLoss& loss,
                                   const Eigen::VectorXd& theta, const Eigen::VectorXd& lo,
                                   const Eigen::VectorXd& hi) {
  const std::unique_ptr<ceres::LossFunction> rho(makeLoss(loss));
  Eigen::VectorXd rw = r;
  Eigen::MatrixXd Jw = J;
  Eigen::Index row = 0;
  for (const Measurement& p : data.points) {
    const Eigen::Index count = p.has_slope ? 2 : 1;
    double w = 1.0;
    if (rho) {
      double out[3];
      rho->Evaluate(r.segment(row, count).squaredNorm(), out);
      w = out[1];
    }
    const double sw = std::sqrt(std::max(0.0, w));
    rw.segment(row, count) *= sw;
    Jw.middleRows(row, count) *= sw;
    row += count;
  }
  const double total = rw.squaredNorm();
  if (!(total > 0.0)) return 0.0;
  // Columns free to move downhill: not at a bound that the gradient pushes against.
  const Eigen::VectorXd g = Jw.transpose() * rw;
  std::vector<Eigen::Index> free;
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    const bool held =
        (theta[j] <= lo[j] + 1e-9 && g[j] > 0.0) || (theta[j] >= hi[j] - 1e-9 && g[j] < 0.0);
    const double norm = Jw.col(j).norm();
    if (!held && norm > 0.0) free.push_back(j);
  }
  if (free.empty()) return 0.0;
  Eigen::MatrixXd A(Jw.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k)
    A.col(static_cast<Eigen::Index>(k)) = Jw.col(free[k]).normalized();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(kIdentifiabilityRatio);
  const Eigen::VectorXd step = svd.solve(rw);
  return (A * step).squaredNorm() / total;
}

/// The options' progress callback after every Ceres iteration (not the initial point), with
/// the RMS of the plain residuals at the accepted θ (not of the loss, which a robust loss
/// makes smaller). A cancel ends the solve keeping the best θ so far.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(const CalibrationOptions& opt, SharedSimulation& sim, const double* theta, bool& cancelled)
      : opt_(opt), sim_(sim), theta_(theta), cancelled_(cancelled) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration == 0 || !opt_.progress) return ceres::SOLVER_CONTINUE;
    const Eigen::VectorXd* r = sim_.residuals(theta_, nullptr);
    const double rms = r ? std::sqrt(r->squaredNorm() / static_cast<double>(r->size()))
                         : std::numeric_limits<double>::quiet_NaN();
    if (!opt_.progress(it.iteration, rms)) {
      cancelled_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;  // the parameters keep the accepted θ
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const CalibrationOptions& opt_;
  SharedSimulation& sim_;
  const double* theta_;
  bool& cancelled_;
};

}  // namespace

CalibrationReport calibrate(const Phantom& phantom, const MeasurementSet& data,
                            const std::vector<FitParameter>& fit, const CalibrationOptions& opt) {
  CalibrationReport rep;
  rep.loss = calibrationLossName(opt.loss);
  const int n = static_cast<int>(fit.size());
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = fit[i].lower;
    hi[i] = fit[i].upper;
  }
  const Eigen::VectorXd theta0 = initialTheta(phantom, fit);
  Eigen::VectorXd theta = theta0.cwiseMax(lo).cwiseMin(hi);
  const Simulated before = simulate(applyParameters(phantom, fit, theta), data);  // throws
  ++rep.evaluations;

  // One residual block per measurement, so that a robust loss acts on each one.
  SharedSimulation sim(phantom, data, fit, opt, rep.evaluations);
  ceres::Problem problem;  // owns the cost, loss and manifold objects
  int m = 0;
  for (const Measurement& p : data.points) {
    const int count = p.has_slope ? 2 : 1;
    problem.AddResidualBlock(new MeasurementCost(sim, m, count, n), makeLoss(opt.loss), theta.data());
    m += count;
  }
  for (int i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(theta.data(), i, lo[i]);
    problem.SetParameterUpperBound(theta.data(), i, hi[i]);
  }
  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = opt.tolerance;
  so.parameter_tolerance = kParameterTolerance;
  so.num_threads = 1;  // the blocks share one simulation
  so.logging_type = ceres::SILENT;
  ProgressCallback progress(opt, sim, theta.data(), rep.cancelled);
  so.callbacks.push_back(&progress);
  so.update_state_every_iteration = true;  // θ is the accepted point when the callback runs
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  rep.iterations = std::clamp(static_cast<int>(summary.iterations.size()) - 1, 0, opt.max_iterations);
  if (rep.cancelled) {
    rep.stop_reason = "cancelled";
  } else if (summary.termination_type == ceres::CONVERGENCE) {
    rep.converged = true;
    rep.stop_reason = "converged (Ceres: " + summary.message + ")";
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    rep.stop_reason = "iteration limit";
  } else {
    rep.stop_reason = "the solver failed (Ceres: " + summary.message + ")";
  }

  // A cost or gradient that is not a finite number is no fit (the loss or a simulation
  // overflowed), whatever Ceres concluded from it.
  auto fail = [&](const std::string& why) {
    rep.failed = true;
    rep.converged = false;
    rep.stop_reason = why;
  };
  int steps_taken = 0;
  for (const ceres::IterationSummary& it : summary.iterations) {
    if (!std::isfinite(it.cost) || !std::isfinite(it.gradient_max_norm)) {
      std::ostringstream why;
      why << "the cost or its gradient is not a finite number at iteration " << it.iteration
          << " (cost " << it.cost << ", gradient " << it.gradient_max_norm << ")";
      fail(why.str());
      break;
    }
    if (it.iteration > 0 && it.step_is_successful) ++steps_taken;
  }
  if (!rep.failed && (!std::isfinite(summary.initial_cost) || !std::isfinite(summary.final_cost))) {
    std::ostringstream why;
    why << "the cost is not a finite number (initial " << summary.initial_cost << ", final "
        << summary.final_cost << ")";
    fail(why.str());
  }

  // Identifiability, from the scaled Jacobian at the solution.
  Eigen::MatrixXd J;
  const Eigen::MatrixXd* at_solution = nullptr;
  const Eigen::VectorXd* r_final = sim.residuals(theta.data(), &at_solution);
  if (r_final) {
    J = *at_solution;
  } else {
    J = Eigen::MatrixXd::Zero(m, n);
  }

  // A loss that rounds residuals away: a cost of 0 where the residuals are not (Cauchy's
  // log(1 + r²/S²) with S far beyond them), Ceres' "converged" at |cost_change|/cost = 0/0.
  const double rms_final =
      r_final ? std::sqrt(r_final->squaredNorm() / static_cast<double>(r_final->size())) : 0.0;
  if (!rep.failed && r_final && !(summary.final_cost > 0.0) && rms_final > kNegligibleResidualMm) {
    std::ostringstream why;
    why << "the loss rounds the cost to 0 although the residuals are not (RMS " << rms_final
        << " mm): its scale is beyond what double precision resolves";
    fail(why.str());
  }
  // No step from a start that is not a minimum: Ceres "converged" where it began (a cost
  // that rounds to 0, a gradient below its tolerance) although the linearised residuals say
  // the parameters can do better.
  if (!rep.failed && !rep.cancelled && steps_taken == 0 && r_final &&
      rms_final > kNegligibleResidualMm) {
    const double fraction = gaussNewtonDecreaseFraction(*r_final, J, data, opt.loss, theta, lo, hi);
    if (fraction > kNoStepDecreaseFraction) {
      std::ostringstream why;
      why << "no step was taken from the start, which is not a minimum (a Gauss-Newton step "
             "would remove "
          << std::setprecision(3) << 100.0 * fraction
          << " % of the weighted squared residual; Ceres: " << summary.message << ")";
      fail(why.str());
    }
  }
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
  // Uncertainty: Cov = σ²·(JᵀJ)⁻¹ at the solution (ceres::Covariance) over the identifiable
  // parameters (the others are held constant and have none), σ² = 2·cost/(m − n_estimated).
  // With a robust loss it is approximate: Ceres corrects J by the loss, and the cost is ½Σρ.
  std::vector<int> fixed;
  for (int j = 0; j < n; ++j) {
    if (!identifiable[j]) fixed.push_back(j);
  }
  const int estimated = n - static_cast<int>(fixed.size());
  const double sigma2 = m > estimated ? 2.0 * summary.final_cost / (m - estimated)
                                      : std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity());
  if (estimated > 0 && std::isfinite(sigma2)) {
    if (!fixed.empty()) problem.SetManifold(theta.data(), new ceres::SubsetManifold(n, fixed));
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;  // a direction the data do not constrain is dropped, not inverted
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
    if (covariance.Compute(blocks, &problem) &&
        covariance.GetCovarianceBlock(theta.data(), theta.data(), c.data())) {
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          if (identifiable[a] && identifiable[b]) cov(a, b) = sigma2 * c(a, b);
        }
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
    fail("the residual after the fit is not a finite number (RMS " +
         std::to_string(rep.rms_after_mm) + " mm)");
  }
  return rep;
}

}  // namespace needlelab
