#include "phantom/scene_diff.h"

#include <span>
#include <variant>

#include "io/numbers.h"
#include "sim/scene_fields.h"

namespace needlelab {

namespace {

template <class R>
std::string valueText(const R& r, const RecordField<R>& f) {
  return std::visit(
      [&](auto m) -> std::string {
        using V = std::remove_cvref_t<decltype(r.*m)>;
        std::string v;
        if constexpr (std::is_same_v<V, std::string>) {
          v = "'" + r.*m + "'";
        } else if constexpr (std::is_same_v<V, bool>) {
          v = r.*m ? "on" : "off";
        } else {
          v = shortestDecimal(static_cast<double>(r.*m));
        }
        return *f.unit ? v + " " + f.unit : v;
      },
      f.member);
}

/// One line per field of `fields` that differs: "<what>: <label> <was> (now <now>)".
template <class R>
void recordDifferences(const std::string& what, const R& was, const R& now,
                       std::span<const RecordField<R>> fields, std::vector<std::string>& out) {
  for (const RecordField<R>& f : fields) {
    const std::string a = valueText(was, f), b = valueText(now, f);
    if (a != b) out.push_back(what + ": " + f.label + " " + a + " (now " + b + ")");
  }
}

const Layer* findLayer(const std::vector<Layer>& layers, const std::string& name) {
  for (const Layer& l : layers) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> sceneDifferences(const Scene& was, const Scene& now) {
  std::vector<std::string> out;
  if (was == now) return out;
  recordDifferences("needle", was.needle, now.needle, needleFields(), out);
  recordDifferences("template", was.needle_template, now.needle_template, templateFields(), out);
  recordDifferences("bevel", was.bevel, now.bevel, bevelFields(), out);
  recordDifferences("tissue model", was.tissue, now.tissue, tissueModelFields(), out);
  recordDifferences("solver", was.solver, now.solver, solverFields(), out);
  for (const Layer& l : was.tissue.layers) {
    if (const Layer* n = findLayer(now.tissue.layers, l.name)) {
      recordDifferences(l.name, l, *n, layerFields(), out);
    } else {
      out.push_back("layer '" + l.name + "' (not now)");
    }
  }
  for (const Layer& l : now.tissue.layers) {
    if (!findLayer(was.tissue.layers, l.name)) out.push_back("no layer '" + l.name + "' (now one)");
  }
  if (was.motion != now.motion) out.push_back("tissue motion differs");
  // Something the tables do not name (a field without a row): say so rather than nothing.
  if (out.empty()) out.push_back("the scene differs");
  return out;
}

std::vector<std::string> sceneWarnings(const Scene& scene) {
  std::vector<std::string> out;
  for (const Layer& l : scene.tissue.layers) {
    if (l.mu_pa == 0.0) {
      out.push_back(l.name + ": μ = 0 Pa, the layer carries no load (the needle passes through it "
                             "as through air)");
    }
  }
  return out;
}

}  // namespace needlelab
