#include "study/variation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/numbers.h"
#include "refusal_words.h"
#include "words.h"

namespace needlelab {

namespace {

// The reasons parseVariation refuses a campaign's variation with (refusal_words.h).
constexpr const char* kNoVariation = "empty variation (give none for no variation)";
constexpr const char* kEmptyItem = "empty item in '%1'";
constexpr const char* kListedTwice = "'%1' is listed twice";
constexpr const char* kUnknownVariation = "unknown variation '%1' (accepted: %2)";
constexpr const char* kNoSuchLayer = "'%1': no layer named '%2' (layers: %3)";
constexpr const char* kBadCv = "'%1': the coefficient of variation '%2' must be a finite decimal number >= 0";
constexpr const char* kBadSd = "'%1': the standard deviation '%2' must be a finite decimal number >= 0";

[[noreturn]] void refuse(const char* pattern, std::initializer_list<std::string> values = {}) {
  throw std::invalid_argument(refusal(pattern, values));
}

using Kind = VariationTerm::Kind;

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!text.empty() && text.back() == sep) out.push_back("");
  return out;
}

/// Indices i of the layers whose end touches the next layer's start (interior boundaries).
std::vector<int> interiorBoundaries(const Scene& scene) {
  std::vector<int> out;
  const std::vector<Layer>& l = scene.tissue.layers;
  for (int i = 0; i + 1 < static_cast<int>(l.size()); ++i) {
    if (l[i].x_end_mm == l[i + 1].x_start_mm) out.push_back(i);
  }
  return out;
}

// The terms. A new term: its Kind, a row here, its draw in sampleScene and its names in
// variationParameterNames.
const VariationKind kVariations[] = {
    {Kind::kMu, "mu", "mu:CV", false, true,
     "every layer's μ × its own log-normal factor of median 1 and coefficient of variation CV"},
    {Kind::kMuLayer, "mu", "mu:LAYER:CV", true, true, "one layer's μ likewise"},
    {Kind::kAlpha, "alpha", "alpha:SD", false, false, "every layer's α + its own normal draw"},
    {Kind::kBoundary, "boundary", "boundary:SD", false, false,
     "every interior layer boundary shifted by a normal draw (SD mm), order and 0.1 mm minimum "
     "thickness kept"},
    {Kind::kBevel, "bevel", "bevel:SD", false, false, "the bevel offset + a normal draw (SD mm)"},
    {Kind::kTref, "tref", "tref:CV", false, true, "every layer's t_ref × its own log-normal factor"},
};

static_assert(std::size(kVariations) == static_cast<std::size_t>(Kind::kTref) + 1,
              "a row in kVariations for every VariationTerm::Kind, in the enum's order");

double logNormalFactor(double cv, Rng& rng) {
  const double sigma = std::sqrt(std::log(1.0 + cv * cv));
  return std::exp(sigma * standardNormal(rng));
}

}  // namespace

std::span<const VariationKind> variationKinds() { return kVariations; }

std::string variationSyntaxList() {
  std::string out;
  for (const VariationKind& k : kVariations) out += std::string(k.syntax) + ", ";
  return out + "or none";
}

std::string variationHelp() {
  std::string out;
  for (const VariationKind& k : kVariations) {
    out += (out.empty() ? "" : "; ") + std::string(k.syntax) + ": " + k.summary;
  }
  return out;
}

VariationSpec parseVariation(const std::string& spec, const Scene& scene) {
  VariationSpec out;
  if (spec == "none") return out;
  if (spec.empty()) refuse(kNoVariation);
  std::vector<std::string> seen;
  for (const std::string& item : split(spec, ',')) {
    if (item.empty()) refuse(kEmptyItem, {spec});
    if (std::find(seen.begin(), seen.end(), item) != seen.end()) refuse(kListedTwice, {item});
    seen.push_back(item);
    const std::vector<std::string> f = split(item, ':');
    const VariationKind* kind = nullptr;
    for (const VariationKind& k : kVariations) {
      if (f[0] == k.id && f.size() == (k.per_layer ? 3u : 2u)) kind = &k;
    }
    if (!kind) refuse(kUnknownVariation, {item, variationSyntaxList()});
    VariationTerm t;
    t.kind = kind->kind;
    if (kind->per_layer) {
      const std::vector<Layer>& layers = scene.tissue.layers;
      const auto it = std::find_if(layers.begin(), layers.end(), [&](const Layer& l) { return l.name == f[1]; });
      if (it == layers.end()) {
        std::string names;
        for (const Layer& l : layers) names += (names.empty() ? "" : ", ") + l.name;
        refuse(kNoSuchLayer, {item, f[1], names});
      }
      t.layer = static_cast<int>(it - layers.begin());
    }
    const std::string& text = f.back();
    const std::optional<double> v = parseDecimal(text);
    if (!v || *v < 0.0) refuse(kind->amount_is_cv ? kBadCv : kBadSd, {item, text});
    t.amount = *v;
    out.terms.push_back(t);
  }
  return out;
}

std::vector<std::string> variationParameterNames(const VariationSpec& spec, const Scene& scene) {
  std::vector<std::string> out;
  const std::vector<Layer>& layers = scene.tissue.layers;
  auto has = [&](Kind k) {
    return std::any_of(spec.terms.begin(), spec.terms.end(), [k](const VariationTerm& t) { return t.kind == k; });
  };
  // μ: one factor per layer that any term varies.
  for (int i = 0; i < static_cast<int>(layers.size()); ++i) {
    const bool varied = has(Kind::kMu) || std::any_of(spec.terms.begin(), spec.terms.end(), [i](const VariationTerm& t) {
                          return t.kind == Kind::kMuLayer && t.layer == i;
                        });
    if (varied) out.push_back("mu_scale:" + layers[i].name);
  }
  if (has(Kind::kAlpha)) {
    for (const Layer& l : layers) out.push_back("alpha_delta:" + l.name);
  }
  if (has(Kind::kBoundary)) {
    for (int i : interiorBoundaries(scene)) {
      out.push_back("boundary_shift_mm:" + layers[i].name + "|" + layers[i + 1].name);
    }
  }
  if (has(Kind::kBevel)) out.push_back("bevel_delta_mm");
  if (has(Kind::kTref)) {
    for (const Layer& l : layers) out.push_back("tref_scale:" + l.name);
  }
  return out;
}

Scene sampleScene(const Scene& nominal, const VariationSpec& spec, Rng& rng, std::vector<double>* values) {
  Scene s = nominal;
  std::vector<Layer>& layers = s.tissue.layers;
  const int n = static_cast<int>(layers.size());
  std::vector<double> mu(n, 1.0), alpha(n, 0.0), tref(n, 1.0);
  const std::vector<int> boundaries = interiorBoundaries(nominal);
  std::vector<double> shift(boundaries.size(), 0.0);
  double bevel = 0.0;
  bool has_mu = false, has_alpha = false, has_boundary = false, has_bevel = false, has_tref = false;
  std::vector<bool> mu_layer(n, false);
  // Draws in the order of the terms, layers in order within a term.
  for (const VariationTerm& t : spec.terms) {
    switch (t.kind) {
      case Kind::kMu:
        has_mu = true;
        for (int i = 0; i < n; ++i) mu[i] *= logNormalFactor(t.amount, rng);
        break;
      case Kind::kMuLayer:
        mu_layer[t.layer] = true;
        mu[t.layer] *= logNormalFactor(t.amount, rng);
        break;
      case Kind::kAlpha:
        has_alpha = true;
        for (int i = 0; i < n; ++i) alpha[i] += t.amount * standardNormal(rng);
        break;
      case Kind::kBoundary:
        has_boundary = true;
        for (double& d : shift) d += t.amount * standardNormal(rng);
        break;
      case Kind::kBevel:
        has_bevel = true;
        bevel += t.amount * standardNormal(rng);
        break;
      case Kind::kTref:
        has_tref = true;
        for (int i = 0; i < n; ++i) tref[i] *= logNormalFactor(t.amount, rng);
        break;
    }
  }
  for (int i = 0; i < n; ++i) {
    layers[i].mu_pa *= mu[i];
    layers[i].alpha += alpha[i];
    layers[i].t_ref_mm *= tref[i];
  }
  s.bevel.offset_mm += bevel;
  // Boundaries shifted, then kept in order with a minimum thickness (forward, then back).
  if (!boundaries.empty()) {
    std::vector<double> b(boundaries.size());
    for (std::size_t k = 0; k < b.size(); ++k) b[k] = layers[boundaries[k]].x_end_mm + shift[k];
    double prev = layers.front().x_start_mm;
    for (std::size_t k = 0; k < b.size(); ++k) prev = b[k] = std::max(b[k], prev + kMinSampledLayerThicknessMm);
    double next = layers.back().x_end_mm;
    for (std::size_t k = b.size(); k-- > 0;) next = b[k] = std::min(b[k], next - kMinSampledLayerThicknessMm);
    for (std::size_t k = 0; k < b.size(); ++k) {
      layers[boundaries[k]].x_end_mm = b[k];
      layers[boundaries[k] + 1].x_start_mm = b[k];
    }
    for (std::size_t k = 0; k < b.size(); ++k) shift[k] = b[k] - nominal.tissue.layers[boundaries[k]].x_end_mm;
  }
  if (values) {
    values->clear();
    for (int i = 0; i < n; ++i) {
      if (has_mu || mu_layer[i]) values->push_back(mu[i]);
    }
    if (has_alpha) values->insert(values->end(), alpha.begin(), alpha.end());
    if (has_boundary) values->insert(values->end(), shift.begin(), shift.end());
    if (has_bevel) values->push_back(bevel);
    if (has_tref) values->insert(values->end(), tref.begin(), tref.end());
  }
  return s;
}

std::vector<const char*> variationRefusalWords() {
  return {kNoVariation, kEmptyItem, kListedTwice, kUnknownVariation, kNoSuchLayer, kBadCv, kBadSd};
}

}  // namespace needlelab
