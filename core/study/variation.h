#pragma once

#include <span>
#include <string>
#include <vector>

#include "control/random.h"
#include "sim/scene.h"

namespace needlelab {

/// Layers may not become thinner than this when their boundaries are shifted.
inline constexpr double kMinSampledLayerThicknessMm = 0.1;

/// How the tissue of a sample differs from the nominal phantom (the study's --vary).
struct VariationTerm {
  enum class Kind {
    kMu,        ///< every layer's μ × its own log-normal factor (median 1, CV `amount`)
    kMuLayer,   ///< one layer's μ likewise
    kAlpha,     ///< every layer's α + its own normal draw (SD `amount`)
    kBoundary,  ///< every interior layer boundary + a normal draw (SD `amount` mm), order kept
    kBevel,     ///< the bevel offset + a normal draw (SD `amount` mm)
    kTref,      ///< every layer's t_ref × its own log-normal factor (CV `amount`)
  };
  Kind kind = Kind::kMu;
  int layer = -1;  ///< For kMuLayer.
  double amount = 0.0;

  bool operator==(const VariationTerm&) const = default;
};

struct VariationSpec {
  std::vector<VariationTerm> terms;  ///< Empty: no variation ("none").
  bool operator==(const VariationSpec&) const = default;
};

/// A kind of variation term: its syntax "id:AMOUNT" or "id:LAYER:AMOUNT" and what it does.
/// The table (study/variation.cpp) is the one list the command line, the window and the
/// docs read; a new term is its Kind, a row there and its draw in sampleScene.
struct VariationKind {
  VariationTerm::Kind kind;
  const char* id;        ///< "mu", "alpha", ...
  const char* syntax;    ///< "mu:CV", "mu:LAYER:CV", "boundary:SD"
  bool per_layer;        ///< Names a layer: id:LAYER:AMOUNT.
  bool amount_is_cv;     ///< The amount is a coefficient of variation (else an SD).
  const char* summary;   ///< One line for --help, tooltips and docs.
};
/// Every kind of term, in the order of the enum.
[[nodiscard]] std::span<const VariationKind> variationKinds();
/// "mu:CV, mu:LAYER:CV, ..., or none", for messages and tooltips.
[[nodiscard]] std::string variationSyntaxList();
/// Every kind's syntax and summary, for --help.
[[nodiscard]] std::string variationHelp();

/// Parses "mu:CV", "mu:LAYER:CV", "alpha:SD", "boundary:SD", "bevel:SD", "tref:CV",
/// comma-separated, or "none"; layers by the scene's names. Throws std::invalid_argument
/// naming the bad item.
[[nodiscard]] VariationSpec parseVariation(const std::string& spec, const Scene& scene);

/// The sampled parameters' names, in the order sampleScene reports their values:
/// mu_scale:<layer>, alpha_delta:<layer>, boundary_shift_mm:<layer>|<layer>,
/// bevel_delta_mm, tref_scale:<layer> (only those the spec varies).
[[nodiscard]] std::vector<std::string> variationParameterNames(const VariationSpec& spec,
                                                               const Scene& scene);

/// A sample of the scene: the nominal one with the spec's random changes, drawn from `rng`
/// in a fixed order. `values` (if given) receives the sampled parameters. A log-normal
/// factor of median 1 and coefficient of variation c is exp(σz), σ² = ln(1 + c²).
[[nodiscard]] Scene sampleScene(const Scene& nominal, const VariationSpec& spec, Rng& rng,
                                std::vector<double>* values = nullptr);

}  // namespace needlelab
