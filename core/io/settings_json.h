#pragma once

// Controller settings as a JSON object, one member per field of controllerSettingFields():
// the session's "controller" and every kept run's settings.

#include <nlohmann/json.hpp>
#include <string>

#include "control/registry.h"
#include "control/settings.h"
#include "io/json_fields.h"

namespace needlelab {

/// Every field of the settings, by its key.
inline nlohmann::json controllerSettingsJson(const ControllerSettings& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const SettingField& f : controllerSettingFields()) {
    std::visit(
        [&](auto member) {
          const auto& v = s.*member;
          if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Eigen::Vector3d>) {
            j[f.key] = {v[0], v[1], v[2]};
          } else {
            j[f.key] = v;
          }
        },
        f.member);
  }
  return j;
}

/// Reads settings written by controllerSettingsJson: `kind` is required, every other field
/// falls back to the kind's defaults; unknown keys are refused; the result is validated.
template <class E>
ControllerSettings controllerSettingsFromJson(const nlohmann::json& j, const JsonFields<E>& f,
                                              const std::string& path) {
  f.object(j, path);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!controllerSettingField(it.key())) f.fail(JsonFields<E>::join(path, it.key()), "unknown field");
  }
  const std::string kind = f.string(j, path, "kind");
  const ControllerKind* k = findControllerKind(kind);
  if (!k) {
    f.fail(JsonFields<E>::join(path, "kind"),
           "unknown controller kind '" + kind + "' (" + controllerKindList() + ")");
  }
  // The kind's defaults (its canonical name parses to them), then every field present.
  ControllerSettings s;
  s.kind = kind;
  s = *k->parse(k->name_of(s));
  for (const SettingField& field : controllerSettingFields()) {
    if (!j.contains(field.key)) continue;
    const std::string at = JsonFields<E>::join(path, field.key);
    const nlohmann::json& v = j.at(field.key);
    std::visit(
        [&](auto member) {
          auto& out = s.*member;
          using T = std::decay_t<decltype(out)>;
          if constexpr (std::is_same_v<T, double>) {
            out = f.numberValue(v, at);
          } else if constexpr (std::is_same_v<T, int>) {
            out = f.integer(j, path, field.key);
          } else if constexpr (std::is_same_v<T, bool>) {
            out = f.boolean(j, path, field.key, out);
          } else if constexpr (std::is_same_v<T, std::string>) {
            out = f.string(j, path, field.key);
          } else if constexpr (std::is_same_v<T, std::uint64_t>) {
            if (!v.is_number_unsigned()) f.fail(at, "expected a non-negative integer");
            out = v.template get<std::uint64_t>();
          } else {
            if (!v.is_array() || v.size() != 3) f.fail(at, "expected 3 numbers");
            for (int i = 0; i < 3; ++i) out[i] = f.numberValue(v[i], JsonFields<E>::index(at, i));
          }
        },
        field.member);
  }
  if (const std::optional<SettingsProblem> p = checkControllerSettings(s)) {
    f.fail(JsonFields<E>::join(path, p->key), p->what);
  }
  return s;
}

}  // namespace needlelab
