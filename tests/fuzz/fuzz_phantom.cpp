// Phantom files: any bytes are parsed or refused with PhantomError; nothing else escapes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/phantom_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)needlelab::parsePhantom(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const needlelab::PhantomError&) {
  }
  return 0;
}
