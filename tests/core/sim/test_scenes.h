#pragma once

#include "io/phantom_file.h"
#include "sim/scene.h"

namespace needlelab::testing {

/// The bundled prostate phantom's scene (MODEL.md defaults).
inline Scene prostateScene() {
  return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json").scene;
}

/// A needle with no tissue and the template switched off.
inline Scene emptyScene() {
  Scene s;
  s.needle_template.enabled = false;
  return s;
}

}  // namespace needlelab::testing
