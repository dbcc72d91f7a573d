#pragma once

#include <nlohmann/json.hpp>
#include <climits>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace needlelab {

/// What makes `text` unacceptable as a NeedleLab JSON document, or empty: a syntax error, a
/// NUL byte, content after the document or a number beyond double's range ("line L, column
/// C: what"), a key twice in one object (named by the key) or nesting deeper than
/// `max_depth`. Linear in the text (json_fields.cpp).
std::string checkStrictJson(const std::string& text, int max_depth);

/// Typed, path-aware access to a JSON document, so that every error names the source file
/// and the field: "prostate.json: layers[2].mu_pa: expected a number, got string".
/// Errors are thrown as E (constructed from the message).
template <class E>
class JsonFields {
 public:
  /// `prefix` is prepended to every field path ("phantom." for a phantom inside a session).
  explicit JsonFields(std::string source, std::string prefix = {})
      : source_(std::move(source)), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw E(source_ + ": " + prefix_ + path + ": " + what);
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  const nlohmann::json& object(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_object()) {
      fail(path.empty() ? (prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1))
                        : path,
           "expected an object, got " + typeName(j));
    }
    return j;
  }

  /// Rejects keys not in `allowed` (catches typos such as "mu" for "mu_pa").
  void onlyKeys(const nlohmann::json& j, const std::string& path,
                std::initializer_list<const char*> allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) fail(join(path, it.key()), "unknown field");
    }
  }

  /// As onlyKeys, for keys listed at run time (a field table's): `allowed(key)` says whether
  /// a key is known.
  template <class Allowed>
  void onlyKeysWhere(const nlohmann::json& j, const std::string& path, Allowed allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!allowed(it.key())) fail(join(path, it.key()), "unknown field");
    }
  }

  const nlohmann::json& member(const nlohmann::json& j, const std::string& path,
                               const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) fail(join(path, key), "missing field");
    return *it;
  }

  double number(const nlohmann::json& j, const std::string& path, const char* key) const {
    return numberValue(member(j, path, key), join(path, key));
  }
  double number(const nlohmann::json& j, const std::string& path, const char* key,
                double fallback) const {
    return j.contains(key) ? number(j, path, key) : fallback;
  }
  double numberValue(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number, got " + typeName(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "must be a finite number");
    return d;
  }
  int integer(const nlohmann::json& j, const std::string& path, const char* key) const {
    const nlohmann::json& v = member(j, path, key);
    if (!v.is_number_integer()) fail(join(path, key), "expected an integer, got " + typeName(v));
    const bool fits = v.is_number_unsigned()
                          ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)
                          : v.get<std::int64_t>() >= INT_MIN && v.get<std::int64_t>() <= INT_MAX;
    if (!fits) fail(join(path, key), "integer out of range (" + v.dump() + ")");
    return v.get<int>();
  }
  int integer(const nlohmann::json& j, const std::string& path, const char* key,
              int fallback) const {
    return j.contains(key) ? integer(j, path, key) : fallback;
  }
  /// Checks the document's format version at `key`: a newer one than `current` is refused
  /// (it may hold fields this NeedleLab would drop); an absent one counts as `absent_means`.
  /// Returns the version.
  int formatVersion(const nlohmann::json& j, const char* key, int current, int absent_means) const {
    const int v = j.contains(key) ? integer(j, "", key) : absent_means;
    if (v > current) {
      fail(key, "format version " + std::to_string(v) +
                    " was written by a newer NeedleLab; this one reads versions up to " +
                    std::to_string(current));
    }
    if (v < 1) fail(key, "format version must be >= 1 (got " + std::to_string(v) + ")");
    return v;
  }
  bool boolean(const nlohmann::json& j, const std::string& path, const char* key,
               bool fallback) const {
    if (!j.contains(key)) return fallback;
    const nlohmann::json& v = j.at(key);
    if (!v.is_boolean()) fail(join(path, key), "expected true or false, got " + typeName(v));
    return v.get<bool>();
  }
  std::string string(const nlohmann::json& j, const std::string& path, const char* key) const {
    const nlohmann::json& v = member(j, path, key);
    if (!v.is_string()) fail(join(path, key), "expected a string, got " + typeName(v));
    return v.get<std::string>();
  }
  std::string string(const nlohmann::json& j, const std::string& path, const char* key,
                     const std::string& fallback) const {
    return j.contains(key) ? string(j, path, key) : fallback;
  }
  const nlohmann::json& array(const nlohmann::json& j, const std::string& path,
                              const char* key) const {
    const nlohmann::json& v = member(j, path, key);
    if (!v.is_array()) fail(join(path, key), "expected an array, got " + typeName(v));
    return v;
  }

  /// Parses a whole document strictly: what checkStrictJson refuses is refused as
  /// "source: what" (with "line L, column C" where the parser knows the place).
  nlohmann::json parse(const std::string& text) const {
    if (const std::string problem = checkStrictJson(text, kMaxDepth); !problem.empty()) {
      throw E(source_ + ": " + problem);
    }
    return nlohmann::json::parse(text);  // checked above: cannot throw
  }
  static constexpr int kMaxDepth = 64;  ///< JSON nesting limit (NeedleLab's formats use < 10).

  /// "line L, column C" of a byte offset.
  static std::string where(const std::string& text, std::size_t byte) {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(col);
  }

  static std::string typeName(const nlohmann::json& v) { return v.type_name(); }

 private:
  std::string source_;
  std::string prefix_;
};

}  // namespace needlelab
