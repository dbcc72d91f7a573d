#pragma once

// A value of a scene record's field other than its present one that keeps the scene valid:
// what the field-table tests set in each field to see it come through a consumer.

#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "sim/scene_fields.h"

namespace needlelab::testing {

/// Sets the field `f` of `record` (a part of `scene`) to a new value for which the scene is
/// still valid; false if none of a few candidates is.
template <class R>
bool nudgeField(Scene& scene, R& record, const RecordField<R>& f) {
  return std::visit(
      [&](auto m) {
        using V = std::remove_cvref_t<decltype(record.*m)>;
        const V old = record.*m;
        std::vector<V> candidates;
        if constexpr (std::is_same_v<V, double>) {
          candidates = {old * 1.03125 + 0.0078125, old * 0.96875 - 0.0078125, old * 1.5,
                        old * 0.5};
          if (f.range) candidates.push_back(0.5 * (f.range->min + f.range->max));
        } else if constexpr (std::is_same_v<V, int>) {
          candidates = {old + 1, old - 1};
        } else if constexpr (std::is_same_v<V, bool>) {
          candidates = {!old};
        } else {
          candidates = {old + " λ"};
        }
        for (const V& c : candidates) {
          if (c == old) continue;
          record.*m = c;
          if (validateScene(scene).empty()) return true;
        }
        record.*m = old;
        return false;
      },
      f.member);
}

}  // namespace needlelab::testing
