#pragma once

#include <cstddef>
#include <string>

namespace needlelab {

/// "12001 targets, more than the limit of 10000": the one wording of the documents' count
/// limits (phantoms/README.md, "Ranges"), whichever check meets them first.
[[nodiscard]] inline std::string overLimit(std::size_t count, const char* things, std::size_t limit) {
  return std::to_string(count) + " " + things + ", more than the limit of " + std::to_string(limit);
}

}  // namespace needlelab
