#pragma once

#include <initializer_list>
#include <string>

namespace needlelab {

/// How the core's sentences for people meet a language. The core keeps them in English; the
/// window passes its translation of each English source text and its locale's numbers (ui's
/// windowWords()). The default, used by the command line and every file, is English with C
/// numbers. The sources a module may pass through `say` are listed by it for translators
/// (controllerNameWords(), stopReasonWords(), planSafetyWords()).
struct Words {
  std::string (*translate)(const char* source) = nullptr;
  /// `v` with `decimals` digits after the point, or the shortest that reads back when < 0.
  std::string (*number)(double v, int decimals) = nullptr;

  /// `source` in this language.
  [[nodiscard]] std::string say(const char* source) const;
  /// `pattern` in this language with %1, %2, … replaced by `args` in order.
  [[nodiscard]] std::string say(const char* pattern, std::initializer_list<std::string> args) const;
  /// `v` as this language writes it (see `number`).
  [[nodiscard]] std::string num(double v, int decimals = -1) const;
};

}  // namespace needlelab
