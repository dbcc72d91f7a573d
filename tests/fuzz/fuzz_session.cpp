// Session files: parsed or refused with SessionError (a bad phantom inside: PhantomError).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/phantom_file.h"
#include "io/session_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)needlelab::parseSession(std::string(reinterpret_cast<const char*>(data), size), "fuzz.nlsession");
  } catch (const needlelab::SessionError&) {
  } catch (const needlelab::PhantomError&) {
  }
  return 0;
}
