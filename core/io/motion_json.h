#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/json_fields.h"
#include "tissue/tissue_motion.h"

namespace needlelab {

class PhantomError;

/// The phantom file's optional `motion` array (phantoms/README.md, "Motion"): one object per
/// moving layer, {layer, lateral_mm or support_n_per_mm, axial_mm, from_depth_mm, to_depth_mm}
/// (numbers default to 0; both lateral_mm and support_n_per_mm are refused by name). Unknown keys and wrong types are refused by name; the values' ranges are
/// validateMotion's (through validateScene).
[[nodiscard]] std::vector<LayerMotion> motionFromJson(const nlohmann::json& doc,
                                                      const JsonFields<PhantomError>& f);
/// The same as JSON (an array; every field written).
[[nodiscard]] nlohmann::json motionJson(const std::vector<LayerMotion>& motion);

}  // namespace needlelab
