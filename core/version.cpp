#include "version.h"

#ifndef NEEDLELAB_VERSION
#error "NEEDLELAB_VERSION must be defined by the build (CMake's PROJECT_VERSION)"
#endif

namespace needlelab {

const char* needlelabVersion() { return NEEDLELAB_VERSION; }

}  // namespace needlelab
