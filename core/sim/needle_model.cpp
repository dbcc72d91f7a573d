#include "sim/needle_model.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tissue/tissue_pair.h"

namespace needlelab {

namespace {

constexpr int kBandwidth = 3;  // Hermite beam: a node's 2 dofs couple to its neighbours' 2.
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

/// Gauss–Legendre nodes and weights on [0, 1].
void gaussLegendre01(int n, std::vector<double>& xi, std::vector<double>& w) {
  static const double kNodes[5][5] = {{0.0},
                                      {-0.5773502691896257, 0.5773502691896257},
                                      {-0.7745966692414834, 0.0, 0.7745966692414834},
                                      {-0.8611363115940526, -0.3399810435848563,
                                       0.3399810435848563, 0.8611363115940526},
                                      {-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640}};
  static const double kWeights[5][5] = {{2.0},
                                        {1.0, 1.0},
                                        {0.5555555555555556, 0.8888888888888888,
                                         0.5555555555555556},
                                        {0.3478548451374538, 0.6521451548625461,
                                         0.6521451548625461, 0.3478548451374538},
                                        {0.2369268850561891, 0.4786286704993665,
                                         0.5688888888888889, 0.4786286704993665,
                                         0.2369268850561891}};
  xi.resize(n);
  w.resize(n);
  for (int k = 0; k < n; ++k) {
    xi[k] = 0.5 * (kNodes[n - 1][k] + 1.0);
    w[k] = 0.5 * kWeights[n - 1][k];
  }
}

/// An Euler–Bernoulli element of length h:
/// EI/h³·[12 6h −12 6h; 6h 4h² −6h 2h²; −12 −6h 12 −6h; 6h 2h² −6h 4h²].
Eigen::Matrix4d beamElementStiffness(double ei, double h) {
  const double c = ei / (h * h * h);
  Eigen::Matrix4d ke;
  ke << 12, 6 * h, -12, 6 * h,  //
      6 * h, 4 * h * h, -6 * h, 2 * h * h,  //
      -12, -6 * h, 12, -6 * h,  //
      6 * h, 2 * h * h, -6 * h, 4 * h * h;
  return ke * c;
}

/// Adds the element stiffness ke between nodes e and e + 1.
void addElement(BandedSpdMatrix& k, int e, const Eigen::Matrix4d& ke) {
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b <= a; ++b) k.addLower(2 * e + a, 2 * e + b, ke(a, b));
  }
}

}  // namespace

Eigen::Vector4d hermiteShape(double xi, double h) {
  const double x2 = xi * xi;
  const double x3 = x2 * xi;
  return {1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3,
          h * (x3 - x2)};
}

Eigen::Vector4d hermiteShapeSlope(double xi, double h) {
  const double x2 = xi * xi;
  return {(-6.0 * xi + 6.0 * x2) / h, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / h,
          3.0 * x2 - 2.0 * xi};
}

Eigen::Vector4d hermiteShapeCurvature(double xi, double h) {
  return {(-6.0 + 12.0 * xi) / (h * h), (-4.0 + 6.0 * xi) / h, (6.0 - 12.0 * xi) / (h * h),
          (6.0 * xi - 2.0) / h};
}

NeedleModel::NeedleModel(Scene scene) : scene_(std::move(scene)) {
  static std::atomic<std::uint64_t> models{0};
  id_ = ++models;  // never 0, the id of no model (a fresh workspace's)
  if (const std::string err = validateScene(scene_); !err.empty()) {
    throw std::invalid_argument(err);
  }
  // Mesh: the nearest whole number of elements to the requested element length.
  elements_ = std::max(1, static_cast<int>(std::lround(scene_.needle.length_mm /
                                                       scene_.needle.element_length_mm)));
  h_ = scene_.needle.length_mm / elements_;
  ei_ = scene_.needle.bendingStiffnessNmm2();

  element_stiffness_ = beamElementStiffness(ei_, h_);
  beam_stiffness_.resize(dofCount(), kBandwidth);
  for (int e = 0; e < elements_; ++e) addElement(beam_stiffness_, e, element_stiffness_);

  beam_max_entry_ = 24.0 * ei_ / (h_ * h_ * h_);  // diagonal v entry shared by two elements
  layer_mu_.clear();
  for (const Layer& l : scene_.tissue.layers) layer_mu_.push_back(l.mu_pa * kPascalToNPerMm2);
  gaussLegendre01(scene_.solver.gauss_points, gauss_xi_, gauss_w_);
  // The supported layers: one more unknown each in Newton.
  layer_support_.assign(scene_.tissue.layers.size(), -1);
  for (const LayerMotion& m : scene_.motion) {
    if (!m.supported()) continue;
    for (std::size_t i = 0; i < scene_.tissue.layers.size(); ++i) {
      if (scene_.tissue.layers[i].name != m.layer) continue;
      layer_support_[i] = static_cast<int>(supports_.size());
      supports_.push_back(Support{static_cast<int>(i), *m.support_n_per_mm});
    }
  }
}

Workspace NeedleModel::makeWorkspace() const {
  Workspace ws;
  ws.tangent.resize(dofCount(), kBandwidth);
  ws.residual.setZero(dofCount());
  ws.rhs.setZero(dofCount());
  ws.constraint_solve.setZero(dofCount());
  ws.backup.setZero(dofCount());
  ws.condensed_beam.resize(dofCount(), kBandwidth);
  ws.condensed_tangent.resize(dofCount(), kBandwidth);
  ws.condensed_dofs.setZero(dofCount());
  ws.converged_dofs.setZero(dofCount());
  // Every element in tissue gives one segment, plus one more per boundary inside it (skin,
  // layer ends, the cut end, and contact points if those split too).
  std::size_t segments = static_cast<std::size_t>(elements_) + 2 * scene_.tissue.layers.size() + 4;
  if (scene_.solver.split_at_contact_points) {
    segments += static_cast<std::size_t>(lengthMm() / scene_.bevel.contact_interval_mm) + 16;
  }
  ws.points.reserve(segments * gauss_xi_.size());
  ws.point_load.reserve(segments * gauss_xi_.size());
  ws.point_tangent.reserve(segments * gauss_xi_.size());
  ws.points_path.reserve(static_cast<std::size_t>(lengthMm() / scene_.bevel.contact_interval_mm + 16));
  if (const int m = supportCount(); m > 0) {
    ws.point_support.reserve(segments * gauss_xi_.size());
    ws.contact_support.reserve(ws.points_path.capacity());
    for (Eigen::VectorXd* v : {&ws.support_u, &ws.support_u0, &ws.support_force, &ws.support_residual,
                               &ws.support_rhs, &ws.support_constraint}) {
      v->setZero(m);
    }
    ws.support_coupling.setZero(dofCount(), m);
    ws.support_solved.setZero(dofCount(), m);
    ws.support_schur.setZero(m, m);
  }
  return ws;
}

SimState NeedleModel::initialState(double y_entry_mm, double x_tip_mm,
                                   const BevelRotation& bevel) const {
  if (!std::isfinite(y_entry_mm) || !std::isfinite(x_tip_mm)) {
    throw std::invalid_argument("initial state: y_entry and x_tip must be finite numbers");
  }
  if (x_tip_mm > 0.0) {
    throw std::invalid_argument("initial state: the tip must start at or before the skin (x <= 0)");
  }
  SimState s;
  s.inputs = Inputs(x_tip_mm - lengthMm(), y_entry_mm, y_entry_mm);
  s.dofs.setZero(dofCount());
  for (int i = 0; i < nodeCount(); ++i) s.dofs[2 * i] = y_entry_mm;
  s.rest_path.reserve(static_cast<std::size_t>(
      lengthMm() / scene_.bevel.contact_interval_mm + 16));
  s.bevel = bevel;
  // A flip is recorded at most once per contact point placed (and per scheduled flip): room
  // for all of them, so that the steps of a run that turns the bevel do not allocate.
  s.bevel.flip_x_mm.reserve(s.rest_path.capacity() + s.bevel.pending_flips_mm.size());
  if (!scene_.motion.empty()) updateMotion(s);  // (unloaded: moving tissue does not load it)
  updateContacts(s);  // straight and unloaded: an equilibrium, no tissue has been cut yet
  return s;
}

bool NeedleModel::templateActive(const Inputs& inputs, double* s_mm) const {
  const TemplateParams& t = scene_.needle_template;
  const double s = t.x_mm - inputs[0];
  if (s_mm) *s_mm = s;
  return t.enabled && s >= t.min_arclength_from_base_mm && s <= lengthMm();
}

template <bool kSpeeds, class F>
void NeedleModel::forEachTissueSegment(const SimState& state, double x_base, F&& f) const {
  const RestPath& path = state.rest_path;
  if (path.empty()) return;
  const double x_cut = path.cutEndMm();
  const std::vector<Layer>& layers = layersOf(state);
  const std::vector<ContactPoint>& pts = path.points();
  if (x_cut <= 0.0 || layers.empty()) return;
  const bool split_at_contacts = scene_.solver.split_at_contact_points;
  const double tie = scene_.solver.contact_tolerance_mm;
  auto near = [tie](double p, double q) { return std::abs(p - q) <= tie; };

  // Elements overlapping the cut tissue [0, x_cut].
  const int e0 = std::max(0, static_cast<int>(std::floor((0.0 - x_base) / h_)));
  const int e1 = std::min(elements_ - 1, static_cast<int>(std::floor((x_cut - x_base) / h_)));
  std::size_t ci = path.segmentIndex(std::max(0.0, x_base + e0 * h_));  // hint: first point > x
  std::size_t li = 0;
  for (int e = e0; e <= e1; ++e) {
    TissueSegment seg;
    seg.element = e;
    seg.xa = x_base + e * h_;
    const double xb = seg.xa + h_;
    const double hi = std::min(xb, x_cut);
    double cursor = std::max(seg.xa, 0.0);
    // Speeds of a segment end along x (see TissueSegment): {advancing, retracting}. At a tie
    // the start is max(element start, boundary), the end min(element end, boundary).
    struct Speed {
      double fwd, back;
    };
    auto speed = [&](double p, const Layer& layer, std::size_t k, bool is_start) {
      const bool on_element = near(p, seg.xa) || near(p, xb);
      const bool fixed = near(p, x_cut) || near(p, layer.x_start_mm) || near(p, layer.x_end_mm) ||
                         (split_at_contacts && ((k < pts.size() && near(p, pts[k].x_mm)) ||
                                                (k > 0 && near(p, pts[k - 1].x_mm))));
      if (!on_element) return Speed{0.0, 0.0};
      if (!fixed) return Speed{1.0, 1.0};
      return is_start ? Speed{1.0, 0.0} : Speed{0.0, 1.0};
    };
    // Walk the element in segments split at layer boundaries (and contact points if asked).
    while (cursor < hi) {
      while (li < layers.size() && layers[li].x_end_mm <= cursor) ++li;
      if (li == layers.size()) return;  // beyond the last layer: air
      const Layer& layer = layers[li];
      const bool inside = cursor >= layer.x_start_mm;
      double next = std::min(hi, inside ? layer.x_end_mm : layer.x_start_mm);
      std::size_t k = ci;
      if (split_at_contacts) {
        while (k < pts.size() && pts[k].x_mm <= cursor) ++k;
        if (k < pts.size()) next = std::min(next, pts[k].x_mm);
        ci = k;
      }
      if (inside) {
        seg.a = cursor;
        seg.b = next;
        if constexpr (kSpeeds) {
          const Speed start_speed = speed(cursor, layer, k, true);
          const Speed end_speed = speed(next, layer, k, false);
          seg.va_fwd = start_speed.fwd;
          seg.va_back = start_speed.back;
          seg.vb_fwd = end_speed.fwd;
          seg.vb_back = end_speed.back;
        }
        seg.layer = static_cast<int>(li);
        f(seg);
      }
      cursor = next;
    }
  }
}

template <class F>
void NeedleModel::forEachTissuePoint(const SimState& state, double x_base, F&& f) const {
  const RestPath& path = state.rest_path;
  if (path.empty()) return;
  const std::vector<ContactPoint>& pts = path.points();
  const int e0 = std::max(0, static_cast<int>(std::floor((0.0 - x_base) / h_)));
  std::size_t ci = path.segmentIndex(std::max(0.0, x_base + e0 * h_));  // first point > x
  // Rest path at x by linear interpolation; x only increases, so ci walks forward.
  auto restAt = [&](double x) {
    while (ci < pts.size() && pts[ci].x_mm <= x) ++ci;
    if (ci == 0) return pts.front().r_mm;
    if (ci == pts.size()) return pts.back().r_mm;
    const ContactPoint& pa = pts[ci - 1];
    const ContactPoint& pb = pts[ci];
    return pa.r_mm + (pb.r_mm - pa.r_mm) * (x - pa.x_mm) / (pb.x_mm - pa.x_mm);
  };
  forEachTissueSegment<false>(state, x_base, [&](const TissueSegment& s) {
    const double len = s.b - s.a;
    for (std::size_t k = 0; k < gauss_xi_.size(); ++k) {
      const double x = s.a + gauss_xi_[k] * len;
      f(s.element, (x - s.xa) / h_, gauss_w_[k] * len, x, restAt(x), s.layer);
    }
  });
}

void NeedleModel::residualAndTangent(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual,
                                     BandedSpdMatrix* tangent) const {
  // Beam part: K_beam·d and K_beam.
  beam_stiffness_.multiply(state.dofs, residual);
  if (tangent) tangent->assign(beam_stiffness_);
  addTissue(state, residual, tangent);
  subtractTemplateForce(state, residual);
}

void NeedleModel::subtractTemplateForce(const SimState& state,
                                        Eigen::Ref<Eigen::VectorXd> residual) const {
  double s_t = 0.0;
  if (!templateActive(state.inputs, &s_t)) return;
  const int e = std::min(elements_ - 1, static_cast<int>(std::floor(s_t / h_)));
  residual.segment<4>(2 * e) -= state.template_force_n * hermiteShape(s_t / h_ - e, h_);
}

void NeedleModel::addTissue(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual,
                            BandedSpdMatrix* tangent) const {
  addTissueAt(state, state.inputs[0], residual, tangent);
}

void NeedleModel::addTissueAt(const SimState& state, double x_base,
                              Eigen::Ref<Eigen::VectorXd> residual, BandedSpdMatrix* tangent) const {
  accumulateTissue(
      state,
      [&](const auto& visit) {
        forEachTissuePoint(state, x_base, [&](int e, double xi, double w, double, double r, int li) {
          visit(TissuePoint{hermiteShape(xi, h_), w, r, e, li});
        });
      },
      residual, tangent);
}

namespace {
#if defined(__SSE2__)
// One element's 4 × 4 tangent block (its lower triangle) held in registers while the
// element's points add to it, as five pairs of entries: (00, 10) (20, 30) (11, 21) (31, 22)
// (32, 33). Each lane adds (w·n_a)·n_b, the scalar expression, so the sums are the same bit
// for bit; in pairs because scalar entries kept on the stack stalled on partial stores.
struct ElementTangent {
  __m128d k0 = _mm_setzero_pd(), k1 = _mm_setzero_pd(), k2 = _mm_setzero_pd(), k3 = _mm_setzero_pd(),
          k4 = _mm_setzero_pd();
  void load(BandedSpdMatrix& m, int e) {
    const int d = 2 * e;
    k0 = _mm_set_pd(m.lower(d + 1, d), m.lower(d, d));  // _mm_set_pd(high, low)
    k1 = _mm_set_pd(m.lower(d + 3, d), m.lower(d + 2, d));
    k2 = _mm_set_pd(m.lower(d + 2, d + 1), m.lower(d + 1, d + 1));
    k3 = _mm_set_pd(m.lower(d + 2, d + 2), m.lower(d + 3, d + 1));
    k4 = _mm_set_pd(m.lower(d + 3, d + 3), m.lower(d + 3, d + 2));
  }
  void store(BandedSpdMatrix& m, int e) const {
    const int d = 2 * e;
    _mm_storel_pd(&m.lower(d, d), k0);
    _mm_storeh_pd(&m.lower(d + 1, d), k0);
    _mm_storel_pd(&m.lower(d + 2, d), k1);
    _mm_storeh_pd(&m.lower(d + 3, d), k1);
    _mm_storel_pd(&m.lower(d + 1, d + 1), k2);
    _mm_storeh_pd(&m.lower(d + 2, d + 1), k2);
    _mm_storel_pd(&m.lower(d + 3, d + 1), k3);
    _mm_storeh_pd(&m.lower(d + 2, d + 2), k3);
    _mm_storel_pd(&m.lower(d + 3, d + 2), k4);
    _mm_storeh_pd(&m.lower(d + 3, d + 3), k4);
  }
  void add(double wt, const Eigen::Vector4d& n) {
    const __m128d n01 = _mm_loadu_pd(n.data());
    const __m128d n23 = _mm_loadu_pd(n.data() + 2);
    const __m128d w = _mm_set1_pd(wt);
    const __m128d wn01 = _mm_mul_pd(w, n01);  // (w·n0, w·n1)
    const __m128d wn23 = _mm_mul_pd(w, n23);
    const __m128d n0 = _mm_unpacklo_pd(n01, n01);
    const __m128d n1 = _mm_unpackhi_pd(n01, n01);
    k0 = _mm_add_pd(k0, _mm_mul_pd(wn01, n0));                                // 00, 10
    k1 = _mm_add_pd(k1, _mm_mul_pd(wn23, n0));                                // 20, 30
    k2 = _mm_add_pd(k2, _mm_mul_pd(_mm_shuffle_pd(wn01, wn23, 1), n1));       // 11, 21
    k3 = _mm_add_pd(k3, _mm_mul_pd(_mm_shuffle_pd(wn23, wn23, 1), _mm_shuffle_pd(n01, n23, 1)));  // 31, 22
    k4 = _mm_add_pd(k4, _mm_mul_pd(_mm_unpackhi_pd(wn23, wn23), n23));        // 32, 33
  }
};
#else
// The lower triangle of one element's 4 × 4 tangent block, row by row, held while the
// element's points add to it.
struct ElementTangent {
  double k[10] = {};
  void load(BandedSpdMatrix& m, int e) {
    int i = 0;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b <= a; ++b) k[i++] = m.lower(2 * e + a, 2 * e + b);
    }
  }
  void store(BandedSpdMatrix& m, int e) const {
    int i = 0;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b <= a; ++b) m.lower(2 * e + a, 2 * e + b) = k[i++];
    }
  }
  void add(double wt, const Eigen::Vector4d& n) {
    int i = 0;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b <= a; ++b) k[i++] += wt * n[a] * n[b];
    }
  }
};
#endif
}  // namespace

/// The system a Newton iteration works on (see newton()): the iterate, the beam's stiffness
/// and the tangent, on the rows from `first` on; the template's element there (−1: none) and
/// its shape functions g at the template.
struct NeedleModel::System {
  const Eigen::VectorXd* dofs = nullptr;
  const BandedSpdMatrix* beam = nullptr;
  BandedSpdMatrix* tangent = nullptr;
  int first = 0;
  int template_element = -1;
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
};

void NeedleModel::residualCached(const SimState& state, Workspace& ws) const {
  ws.converged_valid = false;
  double s_t = 0.0;
  System sys{&state.dofs, &beam_stiffness_, &ws.tangent};
  if (templateActive(state.inputs, &s_t)) {
    sys.template_element = std::min(elements_ - 1, static_cast<int>(std::floor(s_t / h_)));
    sys.g = hermiteShape(s_t / h_ - sys.template_element, h_);
  }
  residualCached(state, sys, ws);
}

void NeedleModel::residualCached(const SimState& state, const System& sys, Workspace& ws) const {
  // As residualAndTangent without the tangent, with the tissue's quadrature points from the
  // cache, in two passes: every point's response (neighbours in one layer two at a time, see
  // tissue_pair.h), then the element-by-element accumulation of accumulateTissue (the same
  // additions in the same order: bit for bit).
  const Eigen::VectorXd& dofs = *sys.dofs;
  ws.converged_valid = false;
  sys.beam->multiply(dofs, ws.residual, sys.first);
  const std::vector<TissuePoint>& points = ws.points;
  const std::size_t n = points.size();
  ws.point_load.resize(n);  // within the reserved capacity
  ws.point_tangent.resize(n);
  double* load = ws.point_load.data();
  double* tangent = ws.point_tangent.data();
  for (std::size_t i = 0; i < n; ++i) {
    const TissuePoint& p = points[i];
    load[i] = p.n.dot(dofs.segment<4>(2 * p.element)) - p.r;  // the compression c
  }
  // Supported tissue: the rest path moves with the iterate's u (from the u0 it was found at).
  const bool supported = !supports_.empty();
  if (supported) {
    for (std::size_t i = 0; i < n; ++i) {
      const PointSupport& ps = ws.point_support[i];
      for (int k = 0; k < 2; ++k) {
        if (ps.support[k] >= 0) {
          load[i] -= ps.weight[k] * (ws.support_u[ps.support[k]] - ws.support_u0[ps.support[k]]);
        }
      }
    }
  }
  const double lambda_min = scene_.tissue.lambda_min;
  const std::vector<Layer>& layers = scene_.tissue.layers;
  for (std::size_t i = 0; i < n;) {
    const int li = points[i].layer;
    const Layer& l = layers[li];
    if (i + 1 < n && points[i + 1].layer == li) {
      const double c[2] = {load[i], load[i + 1]};
      tissueResponsePair(layer_mu_[li], l.alpha, l.t_ref_mm, lambda_min, c, load + i, tangent + i);
      for (std::size_t j = i; j < i + 2; ++j) {
        load[j] = points[j].w * load[j];
        tangent[j] = points[j].w * tangent[j];
      }
      i += 2;
    } else {
      const TissueResponse t = tissueResponse(layer_mu_[li], l.alpha, l.t_ref_mm, lambda_min, load[i]);
      load[i] = points[i].w * t.force_n_per_mm;
      tangent[i] = points[i].w * t.tangent;
      i += 1;
    }
  }
  int element = -1;
  Eigen::Vector4d r_e = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const TissuePoint& p = points[i];
    if (p.element != element) {
      if (element >= 0) ws.residual.segment<4>(2 * element) = r_e;
      element = p.element;
      r_e = ws.residual.segment<4>(2 * element);
    }
    r_e -= load[i] * p.n;
  }
  if (element >= 0) ws.residual.segment<4>(2 * element) = r_e;
  // The template's support g·F_T (as subtractTemplateForce, on the system's element).
  if (sys.template_element >= 0) {
    ws.residual.segment<4>(2 * sys.template_element) -= state.template_force_n * sys.g;
  }
  if (supported) {
    // The needle's force on each supported layer, F_j = Σ w·g·∂r/∂u_j (load = w·q = −w·g),
    // and the springs' residual R_u = K·u − F.
    ws.support_force.setZero();
    for (std::size_t i = 0; i < n; ++i) {
      const PointSupport& ps = ws.point_support[i];
      for (int k = 0; k < 2; ++k) {
        if (ps.support[k] >= 0) ws.support_force[ps.support[k]] -= ps.weight[k] * load[i];
      }
    }
    for (std::size_t j = 0; j < supports_.size(); ++j) {
      ws.support_residual[j] = supports_[j].k_n_per_mm * ws.support_u[j] - ws.support_force[j];
    }
  }
}

void NeedleModel::supportTangentCached(Workspace& ws) const {
  // B_j = Σ w·g'·∂r/∂u_j·N and C = diag(K) + Σ w·g'·(∂r/∂u)(∂r/∂u)ᵀ, from the tangents of
  // the last residualCached (point_tangent = w·g').
  ws.support_coupling.setZero();
  ws.support_schur.setZero();
  for (std::size_t i = 0; i < ws.points.size(); ++i) {
    const TissuePoint& p = ws.points[i];
    const PointSupport& ps = ws.point_support[i];
    const double t = ws.point_tangent[i];
    for (int a = 0; a < 2; ++a) {
      const int ja = ps.support[a];
      if (ja < 0) continue;
      ws.support_coupling.col(ja).segment<4>(2 * p.element) += (t * ps.weight[a]) * p.n;
      for (int b = 0; b < 2; ++b) {
        if (ps.support[b] >= 0) ws.support_schur(ja, ps.support[b]) += t * ps.weight[a] * ps.weight[b];
      }
    }
  }
  for (std::size_t j = 0; j < supports_.size(); ++j) ws.support_schur(j, j) += supports_[j].k_n_per_mm;
}

bool NeedleModel::factorizeSupports(Workspace& ws) const {
  // X = K⁻¹B, column by column, and the Schur complement S = C − BᵀX (symmetric positive
  // definite with the whole system), factorised S = L·Lᵀ in place (its lower triangle).
  const int m = supportCount();
  ws.support_solved = ws.support_coupling;  // same size: no allocation
  for (int j = 0; j < m; ++j) ws.tangent.solveInPlace(ws.support_solved.col(j));
  Eigen::MatrixXd& s = ws.support_schur;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j <= i; ++j) {
      s(i, j) -= ws.support_coupling.col(i).dot(ws.support_solved.col(j));
    }
  }
  for (int j = 0; j < m; ++j) {
    double d = s(j, j);
    for (int k = 0; k < j; ++k) d -= s(j, k) * s(j, k);
    if (!(d > 0.0)) return false;
    s(j, j) = std::sqrt(d);
    for (int i = j + 1; i < m; ++i) {
      double v = s(i, j);
      for (int k = 0; k < j; ++k) v -= s(i, k) * s(j, k);
      s(i, j) = v / s(j, j);
    }
  }
  return true;
}

void NeedleModel::solveBordered(const Workspace& ws, Eigen::Ref<Eigen::VectorXd> rd,
                                Eigen::Ref<Eigen::VectorXd> ru) const {
  // [K −B; −Bᵀ C]·[x; y] = [rd; ru]:  x0 = K⁻¹rd,  y = S⁻¹(ru + Bᵀx0),  x = x0 + K⁻¹B·y.
  const int m = supportCount();
  const Eigen::MatrixXd& l = ws.support_schur;
  ws.tangent.solveInPlace(rd);
  for (int j = 0; j < m; ++j) ru[j] += ws.support_coupling.col(j).dot(rd);
  for (int i = 0; i < m; ++i) {  // L·z = y
    for (int k = 0; k < i; ++k) ru[i] -= l(i, k) * ru[k];
    ru[i] /= l(i, i);
  }
  for (int i = m - 1; i >= 0; --i) {  // Lᵀ·y = z
    for (int k = i + 1; k < m; ++k) ru[i] -= l(k, i) * ru[k];
    ru[i] /= l(i, i);
  }
  for (int j = 0; j < m; ++j) rd += ru[j] * ws.support_solved.col(j);
}

void NeedleModel::findContactSupports(const SimState& state, Workspace& ws) const {
  const std::vector<ContactPoint>& pts = state.rest_path.points();
  const std::vector<Layer>& layers = layersOf(state);
  ws.contact_support.resize(pts.size());  // within the reserved capacity
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int li = layerHoldingMm(layers, pts[i].x_mm);
    ws.contact_support[i] = li >= 0 ? layer_support_[li] : -1;
  }
}

PointSupport NeedleModel::pointSupportAt(const RestPath& path, const std::vector<int>& contact_support,
                                         double x_mm) const {
  // r(x) as forEachTissuePoint interpolates it: between the first point beyond x and the one
  // before, constant beyond the path's ends.
  PointSupport out;
  const std::vector<ContactPoint>& pts = path.points();
  if (pts.empty()) return out;
  const auto it = std::upper_bound(pts.begin(), pts.end(), x_mm,
                                   [](double x, const ContactPoint& p) { return x < p.x_mm; });
  const std::size_t ci = static_cast<std::size_t>(it - pts.begin());
  int sa = -1, sb = -1;
  double wa = 0.0, wb = 0.0;
  if (ci == 0 || ci == pts.size()) {
    sa = contact_support[ci == 0 ? 0 : pts.size() - 1];
    wa = 1.0;
  } else {
    const ContactPoint& pa = pts[ci - 1];
    const ContactPoint& pb = pts[ci];
    wb = (x_mm - pa.x_mm) / (pb.x_mm - pa.x_mm);
    wa = 1.0 - wb;
    sa = contact_support[ci - 1];
    sb = contact_support[ci];
    if (sa == sb) {
      wa = 1.0;
      sb = -1;
    }
  }
  int k = 0;
  if (sa >= 0) {
    out.support[k] = sa;
    out.weight[k++] = wa;
  }
  if (sb >= 0) {
    out.support[k] = sb;
    out.weight[k] = wb;
  }
  return out;
}

void NeedleModel::supportForcesAt(const SimState& state, double x_base, Workspace& ws,
                                  Eigen::Ref<Eigen::VectorXd> out) const {
  out.setZero();
  const TissueParams& tissue = scene_.tissue;
  forEachTissuePoint(state, x_base, [&](int e, double xi, double w, double x, double r, int li) {
    const double c = hermiteShape(xi, h_).dot(state.dofs.segment<4>(2 * e)) - r;
    const Layer& l = tissue.layers[li];
    const double g = -tissueResponse(layer_mu_[li], l.alpha, l.t_ref_mm, tissue.lambda_min, c).force_n_per_mm;
    const PointSupport ps = pointSupportAt(state.rest_path, ws.contact_support, x);
    for (int k = 0; k < 2; ++k) {
      if (ps.support[k] >= 0) out[ps.support[k]] += w * g * ps.weight[k];
    }
  });
}

void NeedleModel::commitSupports(SimState& state, Workspace& ws) const {
  // The supported tissue moves to the solved u, its contact points with it (so that the rest
  // path is what the converged iterate assumed), and keeps the force that holds it there.
  TissueMotionState& motion = state.motion;
  bool moved = false;
  for (std::size_t j = 0; j < supports_.size(); ++j) {
    const int li = supports_[j].layer;
    motion.force_n[li] = ws.support_force[j];
    const double du = ws.support_u[j] - ws.support_u0[j];
    if (du == 0.0) continue;
    moved = true;
    motion.lateral_mm[li] = ws.support_u[j];
    for (std::size_t i = 0; i < ws.contact_support.size(); ++i) {
      if (ws.contact_support[i] == static_cast<int>(j)) state.rest_path.shiftLateral(i, du);
    }
  }
  if (moved) motion.serial = nextMotionSerial();
}

void NeedleModel::findPoints(const SimState& state, Workspace& ws) const {
  // The tissue's quadrature points, fixed for this solve: found again only if the model, the
  // base x or the cut path differ from the last solve's (compared bit for bit, so that the
  // points kept are exactly those that would be found).
  const double x_base = state.inputs[0];
  const std::vector<ContactPoint>& path = state.rest_path.points();
  const bool same_points =
      ws.points_model == id_ && std::bit_cast<std::uint64_t>(ws.points_x_base) == std::bit_cast<std::uint64_t>(x_base) &&
      ws.points_motion == state.motion.serial &&
      ws.points_path.size() == path.size() &&
      (path.empty() || std::memcmp(ws.points_path.data(), path.data(), path.size() * sizeof(ContactPoint)) == 0);
  if (same_points) return;
  ws.converged_valid = false;
  ws.points.clear();
  const bool supported = !supports_.empty();
  if (supported) {
    findContactSupports(state, ws);
    ws.point_support.clear();
  }
  forEachTissuePoint(state, x_base, [&](int e, double xi, double w, double x, double r, int li) {
    ws.points.push_back(TissuePoint{hermiteShape(xi, h_), w, r, e, li});
    if (supported) ws.point_support.push_back(pointSupportAt(state.rest_path, ws.contact_support, x));
  });
  ws.points_model = id_;
  ws.points_x_base = x_base;
  ws.points_motion = state.motion.serial;
  ws.points_path.assign(path.begin(), path.end());  // within the reserved capacity
}

void NeedleModel::borderedResidualAndTangent(const SimState& state,
                                             const Eigen::Ref<const Eigen::VectorXd>& support_u,
                                             Workspace& ws, Eigen::VectorXd& residual,
                                             Eigen::MatrixXd* tangent) const {
  const int n = dofCount();
  const int m = supportCount();
  if (support_u.size() != m) throw std::invalid_argument("borderedResidualAndTangent: one u per support");
  findPoints(state, ws);
  for (int j = 0; j < m; ++j) ws.support_u0[j] = state.motion.lateral_mm[supports_[j].layer];
  ws.support_u = support_u;
  residualCached(state, ws);
  residual.resize(n + m);
  residual.head(n) = ws.residual;
  residual.head<2>().setZero();
  if (m > 0) residual.tail(m) = ws.support_residual;
  if (!tangent) return;
  tangentCached(ws);
  ws.tangent.setIdentityRowCol(0);
  ws.tangent.setIdentityRowCol(1);
  tangent->setZero(n + m, n + m);
  tangent->topLeftCorner(n, n) = ws.tangent.toDense();
  if (m == 0) return;
  supportTangentCached(ws);
  ws.support_coupling.topRows<2>().setZero();
  tangent->topRightCorner(n, m) = -ws.support_coupling;
  tangent->bottomLeftCorner(m, n) = -ws.support_coupling.transpose();
  tangent->bottomRightCorner(m, m) = ws.support_schur;
}

void NeedleModel::tangentCached(Workspace& ws) const {
  tangentCached(System{nullptr, &beam_stiffness_, &ws.tangent}, ws);
}

void NeedleModel::tangentCached(const System& sys, Workspace& ws) const {
  BandedSpdMatrix& tangent = *sys.tangent;
  tangent.assign(*sys.beam, sys.first);
  int element = -1;
  ElementTangent k_e;
  for (std::size_t i = 0; i < ws.points.size(); ++i) {
    const TissuePoint& p = ws.points[i];
    if (p.element != element) {
      if (element >= 0) k_e.store(tangent, element);
      element = p.element;
      k_e.load(tangent, element);
    }
    k_e.add(ws.point_tangent[i], p.n);
  }
  if (element >= 0) k_e.store(tangent, element);
}

bool NeedleModel::condense(int template_element, Workspace& ws) const {
  // The bare needle: elements before the first with a tissue point (ws.points go in
  // increasing x), all of them outside tissue. Kept: the base (clamped), the template's
  // element's two nodes (the template's force acts inside it) and the first loaded element's
  // first node; between two kept nodes the unloaded beam is one cubic.
  const int loaded = ws.points.empty() ? elements_ : ws.points.front().element;
  std::array<int, 4> kept{};
  int count = 0;
  kept[count++] = 0;
  const int et = template_element;
  if (et >= 0 && et < loaded) {
    if (et > 0) kept[count++] = et;
    kept[count++] = et + 1;
  }
  if (kept[count - 1] != loaded) kept[count++] = loaded;
  if (loaded + 1 - count <= 0) return false;  // nothing to eliminate
  if (ws.condensed_model == id_ && count == ws.condensed_kept_count &&
      std::equal(kept.begin(), kept.begin() + count, ws.condensed_kept.begin())) {
    return true;  // built for these nodes
  }
  ws.condensed_model = id_;
  ws.condensed_kept = kept;
  ws.condensed_kept_count = count;
  ws.condensed_first = loaded - (count - 1);
  // K_beam of the chain: the spans between kept nodes as single elements of their length,
  // then the loaded elements, added in the order the full K_beam adds them.
  BandedSpdMatrix& k = ws.condensed_beam;
  k.setZero();
  for (int i = 0; i + 1 < count; ++i) {
    const Eigen::Matrix4d span = beamElementStiffness(ei_, (kept[i + 1] - kept[i]) * h_);
    addElement(k, ws.condensed_first + i, span);
  }
  for (int e = loaded; e < elements_; ++e) addElement(k, e, element_stiffness_);
  return true;
}

void NeedleModel::condenseLoads(const Workspace& ws, Eigen::Ref<Eigen::VectorXd> loads) const {
  // A force f and moment m at a node inside a span act on its kept end nodes as f·N + m·N'
  // (the span's Hermite functions and their slopes there): the fixed-end forces of the
  // unloaded beam, so the condensed system's response is the full one's exactly.
  const int count = ws.condensed_kept_count;
  const int loaded = ws.condensed_kept[count - 1];
  std::array<Eigen::Vector2d, 4> slot;
  for (Eigen::Vector2d& v : slot) v.setZero();
  for (int i = 0; i + 1 < count; ++i) {
    const int a = ws.condensed_kept[i];
    const int b = ws.condensed_kept[i + 1];
    slot[i] += loads.segment<2>(2 * a);
    const double length = (b - a) * h_;
    for (int k = a + 1; k < b; ++k) {
      const double f = loads[2 * k], m = loads[2 * k + 1];
      if (f == 0.0 && m == 0.0) continue;
      const double xi = static_cast<double>(k - a) / (b - a);
      const Eigen::Vector4d end = f * hermiteShape(xi, length) + m * hermiteShapeSlope(xi, length);
      slot[i] += end.head<2>();
      slot[i + 1] += end.tail<2>();
    }
  }
  const int first = 2 * ws.condensed_first;
  loads.head(2 * loaded).setZero();  // the rows below `first` too: nothing stale to read
  for (int i = 0; i + 1 < count; ++i) loads.segment<2>(first + 2 * i) = slot[i];
  loads.segment<2>(2 * loaded) += slot[count - 1];
}

void NeedleModel::expandCondensed(const Workspace& ws, SimState& state) const {
  const int count = ws.condensed_kept_count;
  const int loaded = ws.condensed_kept[count - 1];
  const int rows = dofCount() - 2 * loaded;
  state.dofs.tail(rows) = ws.condensed_dofs.tail(rows);
  for (int i = 0; i + 1 < count; ++i) {
    const int a = ws.condensed_kept[i];
    const int b = ws.condensed_kept[i + 1];
    const Eigen::Vector4d de = ws.condensed_dofs.segment<4>(2 * (ws.condensed_first + i));
    state.dofs.segment<2>(2 * a) = de.head<2>();
    if (b - a < 2) continue;
    // The span's cubic in s = x − x_a: v = v_a + θ_a·s + c2·s² + c3·s³ (the Hermite shape
    // functions of the span's length, summed), by Horner at each eliminated node.
    const double length = (b - a) * h_;
    const double dv = de[2] - de[0];
    const double c2 = (3.0 * dv / length - 2.0 * de[1] - de[3]) / length;
    const double c3 = (de[1] + de[3] - 2.0 * dv / length) / (length * length);
    for (int k = a + 1; k < b; ++k) {
      const double x = (k - a) * h_;
      state.dofs[2 * k] = de[0] + x * (de[1] + x * (c2 + x * c3));
      state.dofs[2 * k + 1] = de[1] + x * (2.0 * c2 + x * (3.0 * c3));
    }
  }
}

template <class Points>
void NeedleModel::accumulateTissue(const SimState& state, Points&& points,
                                   Eigen::Ref<Eigen::VectorXd> residual,
                                   BandedSpdMatrix* tangent) const {
  // ∫ N·k(λ)c dx and ∫ N·Nᵀ·(−dq/dc) dx over the cut tissue, accumulated element by element
  // in registers: every entry receives the same additions in the same order as when added to
  // the global arrays point by point (bit for bit), without the round trip through memory.
  const double lambda_min = scene_.tissue.lambda_min;
  const std::vector<Layer>& layers = scene_.tissue.layers;
  int element = -1;
  Eigen::Vector4d r_e = Eigen::Vector4d::Zero();
  ElementTangent k_e;
  auto flush = [&] {
    if (element < 0) return;
    residual.segment<4>(2 * element) = r_e;
    if (tangent) k_e.store(*tangent, element);
  };
  points([&](const TissuePoint& p) {
    const int e = p.element;
    if (e != element) {
      flush();
      element = e;
      r_e = residual.segment<4>(2 * e);
      if (tangent) k_e.load(*tangent, e);
    }
    const Eigen::Vector4d& n = p.n;
    const double c = n.dot(state.dofs.segment<4>(2 * e)) - p.r;
    const Layer& l = layers[p.layer];
    const TissueResponse t = tissueResponse(layer_mu_[p.layer], l.alpha, l.t_ref_mm, lambda_min, c);
    r_e -= (p.w * t.force_n_per_mm) * n;
    if (tangent) k_e.add(p.w * t.tangent, n);
  });
  flush();
}

namespace {
std::string threeDigits(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}
}  // namespace

bool NeedleModel::newton(SimState& state, Workspace& ws, SolveReport& report) const {
  const SolverParams& sp = scene_.solver;
  const Inputs& u = state.inputs;
  // Template constraint gᵀd = y_template on the element that holds x_T.
  double s_t = 0.0;
  const bool constrained = templateActive(u, &s_t);
  int et = 0;
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  if (constrained) {
    et = std::min(elements_ - 1, static_cast<int>(std::floor(s_t / h_)));
    g = hermiteShape(s_t / h_ - et, h_);
  } else {
    state.template_force_n = 0.0;
  }
  Eigen::Vector4d g_free = g;
  if (et == 0) g_free.head<2>().setZero();  // the base dofs are prescribed

  findPoints(state, ws);
  // Supported layers: their lateral displacements u are unknowns too, from the state's.
  const bool supported = !supports_.empty();
  if (supported) {
    for (std::size_t j = 0; j < supports_.size(); ++j) ws.support_u0[j] = state.motion.lateral_mm[supports_[j].layer];
    ws.support_u = ws.support_u0;
  }
  // The unknowns (SolverParams::every_node_unknown): every node's dofs, or the bare needle's
  // interior nodes condensed out. Unloaded, the beam between two kept nodes is one cubic, the
  // Hermite elements' own: their Schur complement is the single element of the span's length
  // and the eliminated nodes lie on its cubic (expandCondensed), so the discrete system is
  // the same. The condensed system lives in the trailing rows of ws's condensed vectors and
  // matrices, from `first`, the loaded elements at their own indices.
  const bool condensed = !sp.every_node_unknown && !supported && condense(constrained ? et : -1, ws);
  System sys{&state.dofs, &beam_stiffness_, &ws.tangent};
  if (condensed) {
    const int loaded = ws.condensed_kept[ws.condensed_kept_count - 1];
    const int rows = dofCount() - 2 * loaded;
    ws.condensed_dofs.tail(rows) = state.dofs.tail(rows);
    for (int i = 0; i + 1 < ws.condensed_kept_count; ++i) {
      ws.condensed_dofs.segment<2>(2 * (ws.condensed_first + i)) = state.dofs.segment<2>(2 * ws.condensed_kept[i]);
      if (constrained && ws.condensed_kept[i] == et) sys.template_element = ws.condensed_first + i;
    }
    sys = System{&ws.condensed_dofs, &ws.condensed_beam, &ws.condensed_tangent, 2 * ws.condensed_first,
                 sys.template_element};
  }
  if (constrained && sys.template_element < 0) sys.template_element = et;
  sys.g = g;
  Eigen::VectorXd& d = condensed ? ws.condensed_dofs : state.dofs;
  BandedSpdMatrix& tangent = *sys.tangent;
  const int first = sys.first;
  const int te = sys.template_element;  // et in the system's numbering
  const int rows = dofCount() - first;
  // Essential conditions of the clamped base.
  d[first] = u[1];
  d[first + 1] = 0.0;
  auto done = [&](bool ok) {
    if (condensed) expandCondensed(ws, state);
    return ok;
  };
  auto converged = [&] {
    if (supported) {
      commitSupports(state, ws);
    } else {
      // Kept for a solve that starts here (Workspace::converged_valid).
      ws.converged_valid = true;
      ws.converged_first = first;
      ws.converged_force = state.template_force_n;
      ws.converged_dofs.tail(rows) = d.tail(rows);
    }
    return done(true);
  };
  // The last two Newton corrections, ‖Δd‖∞ (mm and slope): what a residual at its rounding
  // floor still hides. None yet: a start below the floor passes only if the floor is small
  // against the load, otherwise it takes a step.
  double last_step = std::numeric_limits<double>::infinity();
  double previous_step = std::numeric_limits<double>::infinity();
  // Modified Newton (SolverParams::tangent_every_iteration): sys.tangent holds a factorised
  // tangent of this solve (and ws.constraint_solve its K⁻¹g) once `factorised`.
  bool factorised = false;
  bool reused = false;  // the last step's tangent was an earlier one
  double previous_norm = std::numeric_limits<double>::infinity();
  for (int iter = 0;; ++iter) {
    // Residual of equilibrium on the free dofs, R(d) − g·F_T: the last converged solve's if
    // this one starts at its iterate (Workspace::converged_valid).
    const bool kept = iter == 0 && ws.converged_valid && !supported && ws.converged_first == first &&
                      std::bit_cast<std::uint64_t>(ws.converged_force) ==
                          std::bit_cast<std::uint64_t>(state.template_force_n) &&
                      std::memcmp(ws.converged_dofs.data() + first, d.data() + first,
                                  sizeof(double) * static_cast<std::size_t>(rows)) == 0;
    if (!kept) {
      residualCached(state, sys, ws);
      ++report.residuals;
    }
    ws.residual[first] = 0.0;
    ws.residual[first + 1] = 0.0;
    double norm = ws.residual.tail(rows).lpNorm<Eigen::Infinity>();
    if (supported) norm = std::max(norm, ws.support_residual.lpNorm<Eigen::Infinity>());
    const double constraint_err =
        constrained ? u[2] - g.dot(d.segment<4>(2 * te)) : 0.0;
    report.residual = norm;
    // The rounding floor of K·d: on fine meshes or stiff needles rounding alone keeps ‖R‖
    // above residual_tol. (Condensed: ‖d‖∞ over the kept nodes; a span's cubic may bulge a
    // little past its ends, which only lowers the floor, the stricter side.)
    const double floor = sp.rounding_floor_factor * kEpsilon * beam_max_entry_ *
                         std::max(1.0, d.tail(rows).lpNorm<Eigen::Infinity>());
    if (!std::isfinite(norm)) {
      report.message = "equilibrium residual is not finite";
      return done(false);
    }
    if (std::abs(constraint_err) <= sp.constraint_tol_mm) {
      if (norm <= sp.residual_tol) return converged();
      // Below the floor only: converged when the floor is small against the load the needle
      // carries (‖K·d‖∞ on the free dofs), or once a Newton correction was negligible, or no
      // longer shrinking (rounding noise: Newton's corrections shrink quadratically until
      // then), or after one step without tissue (linear: that step was exact). A floor above
      // the whole load would otherwise pass the start (a straight needle) after no iteration.
      if (norm <= floor) {
        if (last_step <= sp.rounding_step_tol_mm || (std::isfinite(previous_step) && last_step >= 0.5 * previous_step) ||
            (iter > 0 && ws.points.empty())) {
          return converged();
        }
        sys.beam->multiply(d, ws.rhs, first);
        ws.rhs[first] = 0.0;
        ws.rhs[first + 1] = 0.0;
        if (floor <= sp.rounding_floor_load_fraction * ws.rhs.tail(rows).lpNorm<Eigen::Infinity>()) {
          return converged();
        }
      }
    }
    if (iter >= sp.max_newton_iterations) {
      std::string why;
      if (std::abs(constraint_err) > sp.constraint_tol_mm) {
        why = ", template constraint off by " + threeDigits(constraint_err) + " mm";
      } else if (norm <= floor && norm > sp.residual_tol) {
        why = ", below its rounding floor " + threeDigits(floor) + " N, but the last correction was " +
              threeDigits(last_step) + " mm: the mesh is too fine for this needle's stiffness";
      }
      report.message = "Newton did not converge in " + std::to_string(sp.max_newton_iterations) +
                       " iterations (residual " + threeDigits(norm) + " N" + why + ")";
      return done(false);
    }
    // Newton step: K·Δd − g·F_T' = −(R + g·F_T)… written with the total force F_T':
    //   Δd = a + F_T'·b,  a = K⁻¹(−R_d),  b = K⁻¹g,  F_T' = (e_c − gᵀa)/(gᵀb),
    // where R_d excludes the template force.
    // Modified Newton (SolverParams::tangent_every_iteration): after a step with a fresh
    // tangent that left ‖R‖∞ near the tolerance, the next step reuses its factorisation (the
    // step before says little: the template constraint's error is not in ‖R‖); a reused one
    // is kept while its step shrank ‖R‖∞ enough. Not with supported layers (their bordered
    // Schur complement is refreshed with the tangent).
    const bool refresh =
        sp.tangent_every_iteration || supported || !factorised ||
        (reused ? norm > sp.tangent_reuse_contraction * previous_norm
                : norm > sp.tangent_reuse_residual_factor * sp.residual_tol);
    reused = !refresh;
    previous_norm = norm;
    if (refresh) {
      tangentCached(sys, ws);
      tangent.setIdentityRowCol(first);
      tangent.setIdentityRowCol(first + 1);
      if (!tangent.factorize(first)) {
        report.message = "tangent stiffness is not positive definite";
        return done(false);
      }
      factorised = true;
      ++report.factorisations;
    }
    ws.rhs.tail(rows) = -ws.residual.tail(rows);
    if (constrained) ws.rhs.segment<4>(2 * te) -= state.template_force_n * g_free;
    if (constrained && refresh) {
      ws.constraint_solve.tail(rows).setZero();
      ws.constraint_solve.segment<4>(2 * te) = g_free;
    }
    if (supported) {
      // The bordered system with the supports' unknowns (newton's equations, needle_model.h): factorised K, a Schur complement for u.
      supportTangentCached(ws);
      ws.support_coupling.topRows<2>().setZero();  // the base dofs are prescribed
      if (!factorizeSupports(ws)) {
        report.message = "tangent stiffness with the tissue supports is not positive definite";
        return done(false);
      }
      ws.support_rhs = -ws.support_residual;
      solveBordered(ws, ws.rhs, ws.support_rhs);
      if (constrained) {
        ws.support_constraint.setZero();
        solveBordered(ws, ws.constraint_solve, ws.support_constraint);
      }
    } else if (constrained && refresh) {
      tangent.solveInPlace(ws.rhs, ws.constraint_solve, first);
    } else {
      tangent.solveInPlace(ws.rhs, first);
    }
    if (constrained) {
      const double gb = g_free.dot(ws.constraint_solve.segment<4>(2 * te));
      const double force = (constraint_err - g_free.dot(ws.rhs.segment<4>(2 * te))) / gb;
      ws.rhs.tail(rows) += force * ws.constraint_solve.tail(rows);
      if (supported) ws.support_rhs += force * ws.support_constraint;
      state.template_force_n = force;
    }
    d.tail(rows) += ws.rhs.tail(rows);
    previous_step = last_step;
    last_step = ws.rhs.tail(rows).lpNorm<Eigen::Infinity>();
    if (supported) {
      ws.support_u += ws.support_rhs;
      last_step = std::max(last_step, ws.support_rhs.lpNorm<Eigen::Infinity>());
    }
    ++report.newton_iterations;
    if (!d.tail(rows).allFinite()) {
      report.message = "Newton produced a non-finite configuration";
      return done(false);
    }
  }
}

SolveReport NeedleModel::solveAt(const Inputs& target, SimState& state, Workspace& ws) const {
  SolveReport report;
  if (!target.allFinite()) {
    report.message = "inputs are not finite numbers";
    return report;
  }
  const Inputs from = state.inputs;
  double done = 0.0;  // fraction of the increment already solved
  double step = 1.0;
  while (done < 1.0) {
    const double trial = std::min(step, 1.0 - done);
    ws.backup = state.dofs;
    const double backup_force = state.template_force_n;
    state.inputs = done + trial >= 1.0 ? target : Inputs(from + (done + trial) * (target - from));
    ++report.solves;
    if (newton(state, ws, report)) {
      done += trial;
      continue;
    }
    // Failed: restore the last equilibrium and halve the increment.
    state.dofs = ws.backup;
    state.template_force_n = backup_force;
    state.inputs = from + done * (target - from);
    if (report.halvings >= scene_.solver.max_halvings) {
      report.converged = false;
      report.message = "no equilibrium after " + std::to_string(report.halvings) +
                       " halvings of the input increment: " + report.message;
      return report;
    }
    ++report.halvings;
    step = trial * 0.5;
  }
  report.converged = true;
  report.message.clear();
  return report;
}

bool NeedleModel::updateMotion(SimState& state) const {
  return advanceMotion(scene_.tissue.layers, scene_.motion, tip(state)[0], state.motion, state.rest_path);
}

bool NeedleModel::updateContacts(SimState& state) const {
  const BevelParams& bevel = scene_.bevel;
  const double tol = scene_.solver.contact_tolerance_mm;
  const TipState y = tip(state);
  RestPath& path = state.rest_path;
  bool changed = false;
  // The bevel turns where a flip is scheduled (issue 28); points keep the side they had.
  if (!state.bevel.pending_flips_mm.empty()) applyDueFlips(state.bevel, y[0], tol);
  // Retraction: forget the tissue cut beyond the tip.
  if (!path.empty() && y[0] < path.cutEndMm() - tol) {
    path.truncateBeyond(y[0] + tol);
    changed = true;
  }
  if (path.empty()) {
    // First contact point as the tip reaches the skin.
    if (y[0] >= -tol) {
      path.append({std::max(0.0, y[0]), y[1] + placeWithBevel(state.bevel, bevel.offset_mm, y[0])});
      changed = true;
    }
  } else if (y[0] >= path.last().x_mm + bevel.contact_interval_mm - tol) {
    const double r = bevel.smoothing * y[1] + (1.0 - bevel.smoothing) * path.last().r_mm;
    path.append({y[0], r + placeWithBevel(state.bevel, bevel.offset_mm, y[0])});
    changed = true;
  }
  return changed;
}

SolveReport NeedleModel::moveTo(const Inputs& target, SimState& state, Workspace& ws,
                                ContactUpdate contacts) const {
  SolveReport total;
  if (!target.allFinite()) {
    total.message = "inputs are not finite numbers";
    return total;
  }
  auto accumulate = [&total](const SolveReport& r) {
    total.newton_iterations += r.newton_iterations;
    total.factorisations += r.factorisations;
    total.residuals += r.residuals;
    total.solves += r.solves;
    total.halvings += r.halvings;
    total.residual = r.residual;
    total.message = r.message;
    total.converged = r.converged;
  };
  const bool track = contacts == ContactUpdate::kTrack;
  const Inputs from = state.inputs;
  const double dc = scene_.bevel.contact_interval_mm;
  const double tol = scene_.solver.contact_tolerance_mm;
  const double advance = target[0] - from[0];
  const double x_tip_from = from[0] + lengthMm();
  const double x_tip_goal = target[0] + lengthMm();
  double done = 0.0;  // fraction of the move solved so far
  bool path_changed = false;  // the rest path changed after the last converged solve
  do {
    // Next stop of the tip: at most Δc on, and forward exactly where a contact point is due,
    // so that points land every Δc whatever the move's length.
    const double x_tip = x_tip_from + done * advance;
    double next = x_tip_goal;
    if (advance > 0.0) {
      next = std::min(next, x_tip + dc);
      if (track) {
        const double due = state.rest_path.empty() ? 0.0 : state.rest_path.last().x_mm + dc;
        if (due > x_tip + tol) next = std::min(next, due);
      }
    } else if (advance < 0.0) {
      next = std::max(next, x_tip - dc);
    }
    const double frac =
        advance == 0.0 || std::abs(x_tip_goal - next) <= tol ? 1.0 : (next - x_tip_from) / advance;
    const Inputs u = frac >= 1.0 ? target : Inputs(from + frac * (target - from));
    if (track && !scene_.motion.empty()) {
      // The tissue moves with the tip's depth: where it is at this sub-step's inputs.
      const Inputs at = state.inputs;
      state.inputs = u;
      updateMotion(state);
      state.inputs = at;
    }
    accumulate(solveAt(u, state, ws));
    if (!total.converged) {
      // solveAt left the state at its last equilibrium's dofs: at the previous sub-step's
      // inputs, or part of the way if it halved. Where the tissue changed since (a point added
      // after the previous sub-step, the tissue moved on to this sub-step's depth), bring the
      // tissue back to where the state is and solve it again, so that it is the last
      // converged state with its points, and report the failure that stopped the move.
      const bool moved = track && !scene_.motion.empty() && updateMotion(state);
      if ((path_changed && !scene_.solver.solve_each_new_point) || moved) {
        const SolveReport failed = total;
        accumulate(solveAt(state.inputs, state, ws));
        const bool solved_again = total.converged;
        total.converged = false;
        total.message = failed.message;
        if (!solved_again) {
          total.message += "; nor could the state it stopped in be solved again with its tissue, so that "
                           "state is not an equilibrium";
        }
      }
      return total;
    }
    // A due contact point (or a retraction) changes the tissue. Within the move the next
    // sub-step's solve takes it in (its start is this sub-step's equilibrium without it); at
    // the move's end, or with solver.solve_each_new_point at every sub-step, the state is
    // solved again with it.
    path_changed = track && updateContacts(state);
    if (path_changed && (frac >= 1.0 || scene_.solver.solve_each_new_point)) {
      accumulate(solveAt(u, state, ws));
      if (!total.converged) return total;
    }
    done = frac;
  } while (done < 1.0);
  return total;
}

void NeedleModel::addTissueInsertionDerivative(const SimState& state,
                                               Eigen::Ref<Eigen::VectorXd> out) const {
  // x_base: ∂R/∂x_base of the discretised residual, rest path frozen. As the needle advances
  // by δ, every quadrature point of a segment [a, b] moves along x by (v_a + ξ(v_b − v_a))·δ
  // and along the needle by that minus δ (TissueSegment's end speeds). Differentiating
  //   R_e = Σ_k w_k·(b − a)·N(s_k)ᵀ·g(v(s_k) − r(x_k)),   g = k(λ)·c = −q,
  // gives, with ẋ = dx_k/dx_base, ṡ = ẋ − 1 and g' the tangent −dq/dc:
  //   Ṙ_e = Σ_k w_k·[(v_b − v_a)·N·g + (b − a)·(N'·ṡ·g + N·g'·(v'·ṡ − r'·ẋ))].
  // Boundaries fixed in space (skin, layer interfaces, x_c,max) thus enter through the
  // lengths of the segments they end. The residual has kinks where such a boundary meets a
  // node or the tip, and where a quadrature point meets a contact point (a kink of r): there
  // the derivatives on advancing and on retracting differ, and this returns their mean, the
  // symmetric derivative that central differences converge to.
  const TissueParams& tissue_params = scene_.tissue;
  const RestPath& path = state.rest_path;
  const double tie = scene_.solver.contact_tolerance_mm;
  forEachTissueSegment<true>(state, state.inputs[0], [&](const TissueSegment& sg) {
    const Layer& l = tissue_params.layers[sg.layer];
    const double len = sg.b - sg.a;
    if (len <= tie) return;  // a sliver at a tie: the node terms below
    const Eigen::Vector4d de = state.dofs.segment<4>(2 * sg.element);
    // The derivative as the needle advances (fwd) or retracts: they differ only at kinks.
    auto derivative = [&](double va, double vb, bool fwd, bool* kink) {
      const double dlen = vb - va;
      Eigen::Vector4d dr = Eigen::Vector4d::Zero();
      for (std::size_t k = 0; k < gauss_xi_.size(); ++k) {
        const double x = sg.a + gauss_xi_[k] * len;
        const double xdot = va + gauss_xi_[k] * dlen;
        const double sdot = xdot - 1.0;
        const double xi = (x - sg.xa) / h_;
        const Eigen::Vector4d nv = hermiteShape(xi, h_);
        const Eigen::Vector4d ns = hermiteShapeSlope(xi, h_);
        const double c = nv.dot(de) - path.restAt(x);
        const TissueResponse t =
            tissueResponse(layer_mu_[sg.layer], l.alpha, l.t_ref_mm, tissue_params.lambda_min, c);
        const double load = -t.force_n_per_mm;  // g = k·c
        // r' on the side of x the point moves to.
        const RestPath::SideSlopes rs = path.sideSlopesAt(x, tie);
        if (rs.left != rs.right) *kink = true;
        const double r_slope = (xdot > 0.0) == fwd ? rs.right : rs.left;
        const double cdot = ns.dot(de) * sdot - r_slope * xdot;
        dr += gauss_w_[k] * ((dlen * load + len * t.tangent * cdot) * nv + (len * load * sdot) * ns);
      }
      return dr;
    };
    bool kink = sg.va_fwd != sg.va_back || sg.vb_fwd != sg.vb_back;
    Eigen::Vector4d dr = derivative(sg.va_fwd, sg.vb_fwd, true, &kink);
    if (kink) dr = 0.5 * (dr + derivative(sg.va_back, sg.vb_back, false, &kink));
    out.segment<4>(2 * sg.element) += dr;
  });
  if (!path.empty()) {
    // Kinks: a layer interface or the cut end at a node.
    const double x_cut = path.cutEndMm();
    // g = k·c of the tissue just left (side −1) or right (+1) of x, 0 in air or uncut tissue.
    auto loadBeside = [&](double x, int side, double v) {
      if (side > 0 ? (x < -tie || x >= x_cut - tie) : (x <= tie || x > x_cut + tie)) return 0.0;
      for (std::size_t i = 0; i < layersOf(state).size(); ++i) {
        const Layer& l = layersOf(state)[i];
        const bool in = side > 0 ? (x >= l.x_start_mm - tie && x < l.x_end_mm - tie)
                                 : (x > l.x_start_mm + tie && x <= l.x_end_mm + tie);
        if (in) {
          return -tissueResponse(layer_mu_[i], l.alpha, l.t_ref_mm, tissue_params.lambda_min,
                                 v - path.restAt(x))
                      .force_n_per_mm;
        }
      }
      return 0.0;
    };
    auto atBoundary = [&](double x) {
      if (std::abs(x - x_cut) <= tie) return true;
      for (const Layer& l : layersOf(state)) {
        if (std::abs(x - l.x_start_mm) <= tie || std::abs(x - l.x_end_mm) <= tie) return true;
      }
      return false;
    };
    // Advancing, the element left of the node gains a sliver of the tissue right of the
    // boundary; retracting, the element right of it a sliver of the tissue left of it. The
    // base and the tip have an element on one side only.
    const int j0 = std::max(0, static_cast<int>(std::ceil((-tie - state.inputs[0]) / h_)));
    const int j1 = std::min(elements_, static_cast<int>(std::floor((x_cut + tie - state.inputs[0]) / h_)));
    for (int j = j0; j <= j1; ++j) {
      const double xj = state.inputs[0] + j * h_;
      if (!atBoundary(xj)) continue;
      const double v = state.dofs[2 * j];
      const double gained = j > 0 ? loadBeside(xj, +1, v) : 0.0;
      const double lost = j < elements_ ? loadBeside(xj, -1, v) : 0.0;
      out[2 * j] += 0.5 * (gained - lost);
    }
  }
}

bool NeedleModel::tipJacobian(const SimState& state, Workspace& ws, Eigen::Matrix3d& jacobian,
                              double insertion_scale_mm, StretchSensitivity* stretch) const {
  const int n = dofCount();
  ws.converged_valid = false;  // ws.residual is written below
  // The most compressed point, for the stretch sensitivity: dλ/dv there (0 if clamped).
  int stretch_element = 0;
  double stretch_xi = 0.0, dlambda_dv = 0.0;
  if (stretch) {
    *stretch = StretchSensitivity{};
    const TissueParams& tissue = scene_.tissue;
    forEachTissuePoint(state, state.inputs[0], [&](int e, double xi, double, double x, double r, int li) {
      const double c = hermiteShape(xi, h_).dot(state.dofs.segment<4>(2 * e)) - r;
      const double t = tissue.layers[li].t_ref_mm;
      const double raw = 1.0 - std::abs(c) / t;
      const double lambda = std::max(tissue.lambda_min, raw);
      if (lambda < stretch->min_stretch) {
        stretch->min_stretch = lambda;
        stretch->x_mm = x;
        stretch_element = e;
        stretch_xi = xi;
        dlambda_dv = raw > tissue.lambda_min ? -std::copysign(1.0, c) / t : 0.0;
      }
    });
  }
  // Tangent at the current equilibrium, base dofs eliminated; column 0 of K (the coupling
  // of v_0 to the free dofs) is kept for the y_base column.
  // With supports, the bordered tangent (the supported layers' u follow): the same K from
  // the kept quadrature points, and B, C beside it.
  // From the kept quadrature points (those of the solve that found this equilibrium, mostly):
  // residualCached and tangentCached add what residualAndTangent does, bit for bit. On
  // Newton's condensed system when it has one (SolverParams::every_node_unknown): the
  // linearised equilibrium is the same discrete system, and every load below lies on kept
  // rows but the insertion column's, which condenseLoads moves there.
  const bool supported = !supports_.empty();
  findPoints(state, ws);
  if (supported) {
    for (std::size_t j = 0; j < supports_.size(); ++j) ws.support_u0[j] = state.motion.lateral_mm[supports_[j].layer];
    ws.support_u = ws.support_u0;
  }
  double s_t = 0.0;
  const bool constrained = templateActive(state.inputs, &s_t);
  int et = 0;
  Eigen::Vector4d g = Eigen::Vector4d::Zero(), g_slope = Eigen::Vector4d::Zero();
  if (constrained) {
    et = std::min(elements_ - 1, static_cast<int>(std::floor(s_t / h_)));
    g = hermiteShape(s_t / h_ - et, h_);
    g_slope = hermiteShapeSlope(s_t / h_ - et, h_);
  }
  const bool condensed = !supported && !scene_.solver.every_node_unknown && condense(constrained ? et : -1, ws);
  System sys{&state.dofs, &beam_stiffness_, &ws.tangent};
  if (condensed) {
    const int loaded = ws.condensed_kept[ws.condensed_kept_count - 1];
    const int tail = n - 2 * loaded;
    ws.condensed_dofs.tail(tail) = state.dofs.tail(tail);
    for (int i = 0; i + 1 < ws.condensed_kept_count; ++i) {
      ws.condensed_dofs.segment<2>(2 * (ws.condensed_first + i)) = state.dofs.segment<2>(2 * ws.condensed_kept[i]);
      if (constrained && ws.condensed_kept[i] == et) sys.template_element = ws.condensed_first + i;
    }
    sys = System{&ws.condensed_dofs, &ws.condensed_beam, &ws.condensed_tangent, 2 * ws.condensed_first,
                 sys.template_element};
  }
  if (constrained && sys.template_element < 0) sys.template_element = et;
  sys.g = g;
  BandedSpdMatrix& tangent = *sys.tangent;
  const int first = sys.first;
  const int te = sys.template_element;  // et in the system's numbering
  const int rows = n - first;
  residualCached(state, sys, ws);
  tangentCached(sys, ws);
  if (supported) supportTangentCached(ws);
  double k_base_col[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 1; i <= 3 && i < rows; ++i) k_base_col[i] = tangent.coeff(first + i, first);
  tangent.setIdentityRowCol(first);
  tangent.setIdentityRowCol(first + 1);
  if (!tangent.factorize(first)) return false;
  if (supported) {
    // −∂R_u/∂v_0 = B's row 0, kept for the y_base column before the base rows are dropped.
    ws.support_constraint = ws.support_coupling.row(0).transpose();
    ws.support_rhs = ws.support_constraint;  // (support_constraint is b's u part below)
    ws.support_coupling.topRows<2>().setZero();
    if (!factorizeSupports(ws)) return false;
  }
  // Solves the needle's (or the bordered) system in place; ru is the supports' part.
  auto solve = [&](Eigen::VectorXd& rd, Eigen::VectorXd& ru) {
    if (supported) {
      solveBordered(ws, rd, ru);
    } else {
      tangent.solveInPlace(rd, first);
    }
  };

  Eigen::Vector4d g_free = g;
  if (et == 0) g_free.head<2>().setZero();
  Eigen::VectorXd& b = ws.constraint_solve;  // K⁻¹g
  if (supported) {
    ws.support_residual = ws.support_rhs;  // the y_base column's u part, kept
  }
  if (constrained) {
    b.tail(rows).setZero();
    b.segment<4>(2 * te) = g_free;
    if (supported) ws.support_constraint.setZero();
    solve(b, ws.support_constraint);
  }
  const double gb = constrained ? g_free.dot(b.segment<4>(2 * te)) : 1.0;

  // Solves K·δd − g·δF = rhs, gᵀδd = e_c (rhs in ws.rhs, with its base rows zero) and
  // writes the tip rows of δd into column `col`, after adding the prescribed base motion.
  const int tip_v = 2 * elements_;
  // Solves for δd and, with col ≥ 0, writes its tip rows into J's column col; returns the
  // stretch's implicit derivative dλ/dv·N·δd at the most compressed point.
  auto column = [&](double e_c, double base_dv, int col) {
    ws.rhs[first] = 0.0;
    ws.rhs[first + 1] = 0.0;
    solve(ws.rhs, ws.support_rhs);
    if (constrained) {
      const double df = (e_c - g_free.dot(ws.rhs.segment<4>(2 * te))) / gb;
      ws.rhs.tail(rows) += df * b.tail(rows);
    }
    ws.rhs[first] = base_dv;
    if (col >= 0) {
      jacobian(1, col) = ws.rhs[tip_v];
      jacobian(2, col) = ws.rhs[tip_v + 1];
    }
    return stretch ? dlambda_dv * hermiteShape(stretch_xi, h_).dot(ws.rhs.segment<4>(2 * stretch_element))
                   : 0.0;
  };

  // y_base: the base dof v_0 moves by 1; its coupling goes to the right-hand side.
  ws.rhs.setZero();
  for (int i = 1; i <= 3 && i < rows; ++i) ws.rhs[first + i] = -k_base_col[i];
  if (supported) ws.support_rhs = ws.support_residual;  // −∂R_u/∂v_0
  const double dlambda_base = column(constrained ? -g[0] * (et == 0) : 0.0, 1.0, 1);
  // y_template: only the constraint's right-hand side changes.
  ws.rhs.setZero();
  if (supported) ws.support_rhs.setZero();
  const double dlambda_template = column(constrained ? 1.0 : 0.0, 0.0, 2);

  // x_base: the tissue's ∂R/∂x_base (rest path frozen), then the template's terms; the
  // tissue part as the secant over ±scale, or the point derivative for scale 0.
  const double x_base = state.inputs[0];
  auto insertion = [&](double scale) {
    ws.rhs.setZero();
    if (scale > 0.0) {
      // The secant [R(x_base + ε) − R(x_base − ε)] / 2ε of the tissue's nodal forces.
      ws.residual.setZero();
      addTissueAt(state, x_base + scale, ws.rhs, nullptr);
      addTissueAt(state, x_base - scale, ws.residual, nullptr);
      ws.rhs -= ws.residual;
      ws.rhs *= -0.5 / scale;
    } else {
      addTissueInsertionDerivative(state, ws.rhs);
      ws.rhs = -ws.rhs;
    }
    if (condensed) condenseLoads(ws, ws.rhs);
    if (supported) {
      // −∂R_u/∂x_base = ∂F/∂x_base, as the secant over ±scale (kSupportSecantMm for 0).
      const double h = scale > 0.0 ? scale : kSupportSecantMm;
      supportForcesAt(state, x_base + h, ws, ws.support_rhs);
      supportForcesAt(state, x_base - h, ws, ws.support_residual);
      ws.support_rhs -= ws.support_residual;
      ws.support_rhs *= 0.5 / h;
    }
    double e_c = 0.0;
    if (constrained) {
      // ∂g/∂x_base = −g' (s_T = x_T − x_base): the force term and the constraint both move.
      const Eigen::Vector4d g_slope_free = et == 0 ? Eigen::Vector4d(0, 0, g_slope[2], g_slope[3])
                                                   : g_slope;
      ws.rhs.segment<4>(2 * te) -= state.template_force_n * g_slope_free;
      e_c = g_slope.dot(state.dofs.segment<4>(2 * et));
    }
    return e_c;
  };
  double dlambda_insert = column(insertion(insertion_scale_mm), 0.0, 0);

  // x_tip = x_base + L exactly.
  jacobian.row(0) << 1.0, 0.0, 0.0;

  if (stretch) {
    // The insertion over the wide secant (kStretchSecantMm): the equilibrium's response to
    // the tissue forces' secant, plus the needle sliding through the tissue with its shape
    // frozen.
    const double h = kStretchSecantMm;
    dlambda_insert = column(insertion(h), 0.0, -1);
    dlambda_insert += (minStretchAt(state, x_base + h) - minStretchAt(state, x_base - h)) / (2.0 * h);
    stretch->gradient = Eigen::Vector3d(dlambda_insert, dlambda_base, dlambda_template);
  }
  return true;
}

double NeedleModel::minStretchAt(const SimState& state, double x_base_mm) const {
  const TissueParams& tissue = scene_.tissue;
  double out = 1.0;
  forEachTissuePoint(state, x_base_mm, [&](int e, double xi, double, double, double r, int li) {
    const double c = hermiteShape(xi, h_).dot(state.dofs.segment<4>(2 * e)) - r;
    out = std::min(out, std::max(tissue.lambda_min, 1.0 - std::abs(c) / tissue.layers[li].t_ref_mm));
  });
  return out;
}

TipState NeedleModel::tip(const SimState& state) const {
  const int n = elements_;
  return {state.inputs[0] + lengthMm(), state.dofs[2 * n], state.dofs[2 * n + 1]};
}

Eigen::Vector2d NeedleModel::deflectionAt(const SimState& state, double s_mm) const {
  const int e = std::clamp(static_cast<int>(std::floor(s_mm / h_)), 0, elements_ - 1);
  const double xi = s_mm / h_ - e;
  const Eigen::Vector4d de = state.dofs.segment<4>(2 * e);
  return {hermiteShape(xi, h_).dot(de), hermiteShapeSlope(xi, h_).dot(de)};
}

double NeedleModel::curvatureAt(const SimState& state, double s_mm) const {
  const int e = std::clamp(static_cast<int>(std::floor(s_mm / h_)), 0, elements_ - 1);
  return hermiteShapeCurvature(s_mm / h_ - e, h_).dot(state.dofs.segment<4>(2 * e));
}

NeedleShape NeedleModel::shape(const SimState& state) const {
  NeedleShape out;
  const int nn = nodeCount();
  for (auto* v : {&out.x_mm, &out.y_mm, &out.slope, &out.rest_y_mm, &out.force_n_per_mm,
                  &out.stretch}) {
    v->resize(nn);
  }
  const RestPath& path = state.rest_path;
  const double x_cut = path.empty() ? -std::numeric_limits<double>::infinity() : path.cutEndMm();
  const TissueParams& tissue = scene_.tissue;
  const std::vector<Layer>& layers = layersOf(state);
  for (int i = 0; i < nn; ++i) {
    const double x = state.inputs[0] + i * h_;
    out.x_mm[i] = x;
    out.y_mm[i] = state.dofs[2 * i];
    out.slope[i] = state.dofs[2 * i + 1];
    out.rest_y_mm[i] = std::numeric_limits<double>::quiet_NaN();
    out.force_n_per_mm[i] = 0.0;
    out.stretch[i] = 1.0;
    if (x < 0.0 || x > x_cut) continue;
    out.rest_y_mm[i] = path.restAt(x);
    int li = -1;
    for (int k = 0; k < static_cast<int>(layers.size()) && li < 0; ++k) {
      if (x >= layers[k].x_start_mm && x < layers[k].x_end_mm) li = k;
    }
    if (li < 0) continue;
    const Layer& l = tissue.layers[li];
    const TissueResponse t = tissueResponse(layer_mu_[li], l.alpha, l.t_ref_mm, tissue.lambda_min,
                                            out.y_mm[i] - out.rest_y_mm[i]);
    out.force_n_per_mm[i] = t.force_n_per_mm;
    out.stretch[i] = t.stretch;
  }
  return out;
}

StretchSummary NeedleModel::stretchSummary(const SimState& state) const {
  StretchSummary out;
  const TissueParams& tissue = scene_.tissue;
  forEachTissuePoint(state, state.inputs[0], [&](int e, double xi, double, double x, double r, int li) {
    const double c = hermiteShape(xi, h_).dot(state.dofs.segment<4>(2 * e)) - r;
    const double lambda = std::max(tissue.lambda_min, 1.0 - std::abs(c) / tissue.layers[li].t_ref_mm);
    if (lambda < out.min_stretch) {
      out.min_stretch = lambda;
      out.x_mm = x;
    }
  });
  out.over_compressed = out.min_stretch < tissue.lambda_warn;
  return out;
}

Reactions NeedleModel::reactions(const SimState& state, Workspace& ws) const {
  Reactions out;
  ws.converged_valid = false;  // ws.residual is written below
  residualAndTangent(state, ws.residual, nullptr);
  out.base_force_n = ws.residual[0];
  out.base_moment_nmm = ws.residual[1];
  out.template_force_n = templateActive(state.inputs) ? state.template_force_n : 0.0;
  const TissueParams& tissue = scene_.tissue;
  forEachTissuePoint(state, state.inputs[0], [&](int e, double xi, double w, double, double r, int li) {
    const double v = hermiteShape(xi, h_).dot(state.dofs.segment<4>(2 * e));
    const Layer& l = tissue.layers[li];
    out.tissue_force_n +=
        w * tissueResponse(layer_mu_[li], l.alpha, l.t_ref_mm, tissue.lambda_min, v - r)
                .force_n_per_mm;
  });
  return out;
}

}  // namespace needlelab
