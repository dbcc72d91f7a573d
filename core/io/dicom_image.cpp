#include "io/dicom_image.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace needlelab {

std::string imageSizeProblem(std::int64_t width, std::int64_t height, std::int64_t frames) {
  // Each factor is at most 2^31 (DICOM's are 16-bit, Qt's int): the product is checked
  // factor by factor so that it cannot overflow.
  const bool within = width > 0 && height > 0 && frames > 0 && width <= kMaxImagePixels &&
                      height <= kMaxImagePixels / width &&
                      frames <= kMaxImagePixels / (width * height);
  if (within) return {};
  std::string size = std::to_string(width) + " × " + std::to_string(height) + " pixels";
  if (frames != 1) size += " × " + std::to_string(frames) + " frames";
  return size + ", more than the " + std::to_string(kMaxImagePixels) +
         " pixels (8192 × 8192) NeedleLab reads";
}

bool looksLikeDicom(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[132] = {};
  return in.read(magic, sizeof magic) && std::string(magic + 128, 4) == "DICM";
}

DicomSlice loadDicomSlice(const std::filesystem::path& file) {
  const std::string name = file.string();
  auto fail = [&](const std::string& why) -> ImageError { return ImageError(name + ": " + why); };
  // The header first (parsing stops at the pixel data): the image's size is checked before
  // a deflated or large pixel data element is inflated or read.
  {
    DcmFileFormat header;
    // DCMTK warns that it stopped at the pixel data, as asked: not worth a line on stderr.
    const auto level = DCM_dcmdataLogger.getLogLevel();
    DCM_dcmdataLogger.setLogLevel(OFLogger::ERROR_LOG_LEVEL);
    const OFCondition got = header.loadFileUntilTag(
        name.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_autoDetect, DCM_PixelData);
    DCM_dcmdataLogger.setLogLevel(level);
    if (got.bad()) throw fail(std::string("not a readable DICOM file (") + got.text() + ")");
    DcmDataset* h = header.getDataset();
    Uint16 rows = 0, cols = 0;
    Sint32 frames = 1;
    // A missing or empty size is refused below, with the rest of the header's problems.
    if (h->findAndGetUint16(DCM_Rows, rows).good() &&
        h->findAndGetUint16(DCM_Columns, cols).good() && rows > 0 && cols > 0) {
      if (h->findAndGetSint32(DCM_NumberOfFrames, frames).bad() || frames < 1) frames = 1;
      if (const std::string why = imageSizeProblem(cols, rows, frames); !why.empty())
        throw fail(why);
    }
  }
  DcmFileFormat ff;
  const OFCondition loaded = ff.loadFile(name.c_str());
  if (loaded.bad()) throw fail(std::string("not a readable DICOM file (") + loaded.text() + ")");
  DcmDataset* ds = ff.getDataset();
  auto u16 = [&](const DcmTagKey& tag, const char* what) {
    Uint16 v = 0;
    if (ds->findAndGetUint16(tag, v).bad()) throw fail(std::string("no ") + what);
    return v;
  };
  const Uint16 rows = u16(DCM_Rows, "Rows"), cols = u16(DCM_Columns, "Columns");
  const Uint16 bits = u16(DCM_BitsAllocated, "BitsAllocated");
  Uint16 samples = 1, representation = 0, u = 0;
  if (ds->findAndGetUint16(DCM_SamplesPerPixel, u).good()) samples = u;
  if (ds->findAndGetUint16(DCM_PixelRepresentation, u).good()) representation = u;
  OFString photometric;
  ds->findAndGetOFString(DCM_PhotometricInterpretation, photometric);
  if (samples != 1 || (photometric != "MONOCHROME1" && photometric != "MONOCHROME2")) {
    throw fail("only monochrome images are read (PhotometricInterpretation '" +
               std::string(photometric.c_str()) + "', " + std::to_string(samples) + " samples per pixel)");
  }
  if (bits != 8 && bits != 16) throw fail(std::to_string(bits) + " bits per pixel (8 or 16 are read)");
  if (rows == 0 || cols == 0) throw fail("an empty image");
  const E_TransferSyntax xfer = ds->getOriginalXfer();
  if (DcmXfer(xfer).isEncapsulated()) {
    throw fail(std::string("compressed pixel data (") + DcmXfer(xfer).getXferName() + ") is not read");
  }
  const std::size_t n = static_cast<std::size_t>(rows) * cols;
  // Bits Stored and High Bit: the value's bits within each sample (the rest may be overlays).
  Uint16 stored = bits, high = static_cast<Uint16>(bits - 1);
  if (ds->findAndGetUint16(DCM_BitsStored, u).good() && u >= 1 && u <= bits) stored = u;
  if (ds->findAndGetUint16(DCM_HighBit, u).good() && u + 1 >= stored && u < bits) high = u;
  const unsigned shift = high + 1u - stored;
  const std::uint32_t mask = (stored >= 32 ? 0xffffffffu : ((1u << stored) - 1u));
  auto sample = [&](std::uint32_t raw) -> double {
    const std::uint32_t v = (raw >> shift) & mask;
    if (representation && (v >> (stored - 1)) & 1u) return static_cast<double>(v) - static_cast<double>(1ull << stored);
    return static_cast<double>(v);
  };
  std::vector<double> values;
  // The pixel data as 8- or 16-bit samples: length checked before anything is allocated.
  auto convert = [&](const OFCondition& got, const auto* p, unsigned long count) {
    if (got.bad() || !p || count < n) {
      throw fail("pixel data missing or shorter than Rows × Columns (" + std::to_string(count) + " of " +
                 std::to_string(n) + " samples)");
    }
    values.resize(n);
    for (std::size_t k = 0; k < n; ++k) values[k] = sample(p[k]);
  };
  unsigned long count = 0;
  if (bits == 8) {
    const Uint8* p = nullptr;
    const OFCondition got = ds->findAndGetUint8Array(DCM_PixelData, p, &count);
    convert(got, p, count);
  } else {
    const Uint16* p = nullptr;
    const OFCondition got = ds->findAndGetUint16Array(DCM_PixelData, p, &count);
    convert(got, p, count);
  }
  // DCMTK's findAndGet* set the value to 0 when the tag is absent: read into temporaries.
  Float64 slope = 1.0, intercept = 0.0, v = 0.0;
  if (ds->findAndGetFloat64(DCM_RescaleSlope, v).good() && v != 0.0 && std::isfinite(v)) slope = v;
  if (ds->findAndGetFloat64(DCM_RescaleIntercept, v).good() && std::isfinite(v)) intercept = v;
  for (double& x : values) x = x * slope + intercept;

  DicomSlice s;
  s.width = cols;
  s.height = rows;
  s.bits_allocated = bits;
  // PixelSpacing is (between rows, between columns): y first.
  for (const DcmTagKey& tag : {DCM_PixelSpacing, DCM_ImagerPixelSpacing}) {
    Float64 row_spacing = 0.0, col_spacing = 0.0;
    if (ds->findAndGetFloat64(tag, row_spacing, 0).good() && ds->findAndGetFloat64(tag, col_spacing, 1).good() &&
        row_spacing > 0.0 && col_spacing > 0.0 && std::isfinite(row_spacing) && std::isfinite(col_spacing)) {
      s.has_spacing = true;
      s.spacing_mm = {col_spacing, row_spacing};
      break;
    }
  }
  Float64 center = 0.0, width = 0.0;
  if (ds->findAndGetFloat64(DCM_WindowCenter, center).good() && ds->findAndGetFloat64(DCM_WindowWidth, width).good() &&
      width >= 1.0) {
    s.window_center = center;
    s.window_width = width;
  } else {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    s.window_center = 0.5 * (*lo + *hi);
    s.window_width = std::max(1.0, *hi - *lo);
  }
  // The DICOM linear window (PS3.3 C.11.2.1.2).
  const double c = s.window_center, w = s.window_width;
  s.gray.resize(n);
  const bool invert = photometric == "MONOCHROME1";
  for (std::size_t k = 0; k < n; ++k) {
    double g = w <= 1.0 ? (values[k] <= c - 0.5 ? 0.0 : 1.0) : ((values[k] - (c - 0.5)) / (w - 1.0) + 0.5);
    g = std::clamp(g, 0.0, 1.0);
    if (invert) g = 1.0 - g;
    s.gray[k] = static_cast<std::uint8_t>(std::lround(g * 255.0));
  }
  return s;
}

}  // namespace needlelab
