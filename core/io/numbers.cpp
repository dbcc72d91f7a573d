#include "io/numbers.h"

#include <locale.h>
#include <stdlib.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <limits>

namespace needlelab {

std::optional<double> parseDecimal(std::string_view text) {
  if (text.empty()) return std::nullopt;
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    // Underflow (1e-320, a subnormal, or 1e-400, which rounds to 0) is a number; overflow
    // is not. strtod tells them apart, in the C locale whatever the user's.
    static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
    const std::string copy(text);
    const double u = strtod_l(copy.c_str(), nullptr, c_locale);
    if (std::isfinite(u) && std::abs(u) < 1.0) return u;
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parseInteger(std::string_view text) {
  if (text.empty()) return std::nullopt;
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v, 10);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return std::nullopt;
  return static_cast<int>(v);
}

std::optional<unsigned long long> parseUnsigned64(std::string_view text) {
  if (text.empty() || text.front() == '-') return std::nullopt;
  unsigned long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v, 10);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

std::string shortestDecimal(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

}  // namespace needlelab
