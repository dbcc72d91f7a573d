#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace needlelab {

/// A finite decimal number spelled out in full ("1.5", "-2e-3"): no blanks, no sign '+',
/// no hexadecimal, no "inf" or "nan", nothing after it. nullopt otherwise.
[[nodiscard]] std::optional<double> parseDecimal(std::string_view text);

/// A decimal integer ("-12") that fits an int, spelled out in full. nullopt otherwise.
[[nodiscard]] std::optional<int> parseInteger(std::string_view text);

/// A decimal unsigned 64-bit integer ("42"), spelled out in full. nullopt otherwise.
[[nodiscard]] std::optional<unsigned long long> parseUnsigned64(std::string_view text);

/// The shortest decimal text that parseDecimal reads back as exactly v (for names such as
/// "mech*1.2").
[[nodiscard]] std::string shortestDecimal(double v);

}  // namespace needlelab
