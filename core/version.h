#pragma once

namespace needlelab {

/// The project version (CMake's PROJECT_VERSION), e.g. "0.2.0".
[[nodiscard]] const char* needlelabVersion();

}  // namespace needlelab
