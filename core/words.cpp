#include "words.h"

#include <charconv>
#include <vector>

#include "io/numbers.h"

namespace needlelab {

std::string Words::say(const char* source) const {
  return translate ? translate(source) : std::string(source);
}

std::string Words::say(const char* pattern, std::initializer_list<std::string> args) const {
  const std::string text = say(pattern);
  const std::vector<std::string> a(args);
  std::string out;
  out.reserve(text.size() + 16);
  for (std::size_t i = 0; i < text.size(); ++i) {
    // %1 … %9 (a translation may reorder them); any other '%' is itself ("−50 %").
    if (text[i] == '%' && i + 1 < text.size() && text[i + 1] >= '1' && text[i + 1] <= '9' &&
        static_cast<std::size_t>(text[i + 1] - '1') < a.size()) {
      out += a[static_cast<std::size_t>(text[i + 1] - '1')];
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string Words::num(double v, int decimals) const {
  if (number) return number(v, decimals);
  if (decimals < 0) return shortestDecimal(v);
  char buf[400];  // to_chars: no locale (printf's would follow the window's LC_NUMERIC)
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}

}  // namespace needlelab
