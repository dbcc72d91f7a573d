#pragma once

#include <string>
#include <vector>

#include "sim/scene.h"

namespace needlelab {

/// How the scene `was` differs from `now`, one line per difference, for people and in the
/// field tables' words: "prostate: μ 1600 Pa (now 4000 Pa)", "layer 'cyst' (not now)",
/// "needle: E 200000 MPa (now 190000 MPa)", "tissue motion differs". Layers are matched by
/// name. Empty when the scenes are equal.
[[nodiscard]] std::vector<std::string> sceneDifferences(const Scene& was, const Scene& now);

/// Values a phantom may have that make no physical sense although they are in range, one line
/// each: "prostate: μ = 0 Pa, the layer carries no load (the needle passes through it as
/// through air)". Empty when there are none.
[[nodiscard]] std::vector<std::string> sceneWarnings(const Scene& scene);

}  // namespace needlelab
