// Measurement CSVs against the bundled phantom: parsed or refused with MeasurementError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/measurements_csv.h"
#include "io/phantom_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const needlelab::Phantom phantom = needlelab::loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  try {
    (void)needlelab::parseMeasurements(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv",
                                       phantom.scene);
  } catch (const needlelab::MeasurementError&) {
  }
  return 0;
}
