#include "io/dicom_image.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <optional>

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

namespace {

/// DCMTK's decoders for JPEG (baseline, extended, lossless), JPEG-LS and RLE, registered once
/// for the process. The JPEG decoder converts YCbCr to RGB where the file says YBR.
void registerDecoders() {
  static std::once_flag once;
  std::call_once(once, [] {
    DJDecoderRegistration::registerCodecs();
    DJLSDecoderRegistration::registerCodecs();
    DcmRLEDecoderRegistration::registerCodecs();
  });
}

/// How the samples of a pixel are laid out, from PhotometricInterpretation.
enum class Colour { kMonochrome1, kMonochrome2, kRgb, kYbrFull, kYbrFull422 };

/// The spacing of the first ultrasound region calibrated in cm along both axes
/// (SequenceOfUltrasoundRegions, PS3.3 C.8.5.5: PhysicalUnits 3 = cm, PhysicalDelta in those
/// units a pixel), in mm as (x, y); none if there is no such region.
std::optional<std::array<double, 2>> ultrasoundSpacingMm(DcmDataset* ds) {
  constexpr Uint16 kCentimetre = 3;
  for (unsigned long k = 0;; ++k) {
    DcmItem* region = nullptr;
    if (ds->findAndGetSequenceItem(DCM_SequenceOfUltrasoundRegions, region, static_cast<int>(k)).bad() || !region)
      return std::nullopt;
    Uint16 unit_x = 0, unit_y = 0;
    Float64 dx = 0.0, dy = 0.0;
    if (region->findAndGetUint16(DCM_PhysicalUnitsXDirection, unit_x).good() &&
        region->findAndGetUint16(DCM_PhysicalUnitsYDirection, unit_y).good() && unit_x == kCentimetre &&
        unit_y == kCentimetre && region->findAndGetFloat64(DCM_PhysicalDeltaX, dx).good() &&
        region->findAndGetFloat64(DCM_PhysicalDeltaY, dy).good() && std::isfinite(dx) && std::isfinite(dy) &&
        dx > 0.0 && dy != 0.0) {
      // Some systems write PhysicalDeltaY negative (rows going up): its size is the spacing.
      return std::array<double, 2>{10.0 * dx, 10.0 * std::fabs(dy)};
    }
  }
}

}  // namespace

DicomSlice loadDicomSlice(const std::filesystem::path& file, int frame) {
  const std::string name = file.string();
  auto fail = [&](const std::string& why) -> ImageError { return ImageError(name + ": " + why); };
  if (frame < 0) throw fail("frame " + std::to_string(frame) + " (frames count from 0)");
  registerDecoders();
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
  if (rows == 0 || cols == 0) throw fail("an empty image");
  // Compressed pixel data are decoded by DCMTK's codecs; what none of them decodes (JPEG 2000
  // in Debian's DCMTK, MPEG video) is refused by its transfer syntax.
  const E_TransferSyntax xfer = ds->getOriginalXfer();
  const DcmXfer original(xfer);
  if (original.isEncapsulated()) {
    const OFCondition decoded = ds->chooseRepresentation(EXS_LittleEndianExplicit, nullptr);
    if (decoded.bad() || !ds->canWriteXfer(EXS_LittleEndianExplicit)) {
      throw fail(std::string("compressed pixel data in the transfer syntax ") + original.getXferName() + " (" +
                 original.getXferID() + "), which NeedleLab cannot decode (it decodes JPEG, JPEG-LS and RLE)");
    }
  }
  const Uint16 bits = u16(DCM_BitsAllocated, "BitsAllocated");
  Uint16 samples = 1, representation = 0, planar = 0, u = 0;
  if (ds->findAndGetUint16(DCM_SamplesPerPixel, u).good()) samples = u;
  if (ds->findAndGetUint16(DCM_PixelRepresentation, u).good()) representation = u;
  if (ds->findAndGetUint16(DCM_PlanarConfiguration, u).good()) planar = u;
  // Read after decoding: the JPEG decoder turns YBR_FULL_422 into RGB and says so.
  OFString photometric;
  ds->findAndGetOFString(DCM_PhotometricInterpretation, photometric);
  const std::string pi = photometric.c_str();
  Colour colour{};
  if (samples == 1 && pi == "MONOCHROME1") colour = Colour::kMonochrome1;
  else if (samples == 1 && pi == "MONOCHROME2") colour = Colour::kMonochrome2;
  else if (samples == 3 && pi == "RGB") colour = Colour::kRgb;
  else if (samples == 3 && pi == "YBR_FULL") colour = Colour::kYbrFull;
  else if (samples == 3 && pi == "YBR_FULL_422") colour = Colour::kYbrFull422;
  else {
    throw fail("PhotometricInterpretation '" + pi + "' with " + std::to_string(samples) +
               " samples per pixel is not read (MONOCHROME1/2, RGB, YBR_FULL and YBR_FULL_422 are)");
  }
  const bool monochrome = colour == Colour::kMonochrome1 || colour == Colour::kMonochrome2;
  if (bits != 8 && bits != 16) throw fail(std::to_string(bits) + " bits per pixel (8 or 16 are read)");
  Sint32 frames = 1;
  if (ds->findAndGetSint32(DCM_NumberOfFrames, frames).bad() || frames < 1) frames = 1;
  if (frame >= frames) {
    throw fail("frame " + std::to_string(frame) + " asked for, but the file has " + std::to_string(frames) +
               (frames == 1 ? " frame" : " frames") + " (counted from 0)");
  }
  const std::size_t n = static_cast<std::size_t>(rows) * cols;
  // Samples a frame holds: YBR_FULL_422 stores two luminances and one Cb, Cr pair per two
  // pixels (PS3.3 C.7.6.3.1.2), so two samples a pixel.
  const std::size_t per_frame = colour == Colour::kYbrFull422 ? 2 * n : n * samples;
  if (colour == Colour::kYbrFull422 && cols % 2 != 0) throw fail("YBR_FULL_422 with an odd number of columns");
  // Bits Stored and High Bit: the value's bits within each sample (the rest may be overlays).
  Uint16 stored = bits, high = static_cast<Uint16>(bits - 1);
  if (ds->findAndGetUint16(DCM_BitsStored, u).good() && u >= 1 && u <= bits) stored = u;
  if (ds->findAndGetUint16(DCM_HighBit, u).good() && u + 1 >= stored && u < bits) high = u;
  const unsigned shift = high + 1u - stored;
  const std::uint32_t mask = (stored >= 32 ? 0xffffffffu : ((1u << stored) - 1u));
  auto sample = [&](std::uint32_t raw) -> double {
    const std::uint32_t v = (raw >> shift) & mask;
    if (monochrome && representation && (v >> (stored - 1)) & 1u)
      return static_cast<double>(v) - static_cast<double>(1ull << stored);
    return static_cast<double>(v);
  };
  std::vector<double> values;
  // The chosen frame's pixel values (the luminance for colour images): the length is checked
  // before anything is allocated.
  auto convert = [&](const OFCondition& got, const auto* p, unsigned long count) {
    const std::size_t needed = per_frame * static_cast<std::size_t>(frames);
    if (got.bad() || !p || count < needed) {
      throw fail("pixel data missing or shorter than Rows × Columns × samples × frames (" + std::to_string(count) +
                 " of " + std::to_string(needed) + " samples)");
    }
    const auto* f = p + per_frame * static_cast<std::size_t>(frame);
    values.resize(n);
    switch (colour) {
      case Colour::kMonochrome1:
      case Colour::kMonochrome2:
        for (std::size_t k = 0; k < n; ++k) values[k] = sample(f[k]);
        break;
      case Colour::kRgb:
        // Rec. 601 luma, the Y of YBR_FULL (PS3.3 C.7.6.3.1.2).
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t r = planar ? k : 3 * k, g = planar ? n + k : 3 * k + 1, b = planar ? 2 * n + k : 3 * k + 2;
          values[k] = 0.299 * sample(f[r]) + 0.587 * sample(f[g]) + 0.114 * sample(f[b]);
        }
        break;
      case Colour::kYbrFull:
        for (std::size_t k = 0; k < n; ++k) values[k] = sample(f[planar ? k : 3 * k]);
        break;
      case Colour::kYbrFull422:
        // Y1 Y2 Cb Cr for each pair of pixels of a row.
        for (std::size_t k = 0; k < n; ++k) values[k] = sample(f[4 * (k / 2) + k % 2]);
        break;
    }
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
  DicomSlice s;
  s.width = cols;
  s.height = rows;
  s.bits_allocated = bits;
  s.frame = frame;
  s.frames = frames;
  s.photometric = pi;
  s.transfer_syntax = original.getXferName();
  // PixelSpacing is (between rows, between columns): y first.
  for (const DcmTagKey& tag : {DCM_PixelSpacing, DCM_ImagerPixelSpacing}) {
    Float64 row_spacing = 0.0, col_spacing = 0.0;
    if (ds->findAndGetFloat64(tag, row_spacing, 0).good() && ds->findAndGetFloat64(tag, col_spacing, 1).good() &&
        row_spacing > 0.0 && col_spacing > 0.0 && std::isfinite(row_spacing) && std::isfinite(col_spacing)) {
      s.has_spacing = true;
      s.spacing_mm = {col_spacing, row_spacing};
      s.spacing_source = tag == DCM_PixelSpacing ? "PixelSpacing" : "ImagerPixelSpacing";
      break;
    }
  }
  if (!s.has_spacing) {
    if (const auto us = ultrasoundSpacingMm(ds)) {
      s.has_spacing = true;
      s.spacing_mm = *us;
      s.spacing_source = "SequenceOfUltrasoundRegions";
    }
  }
  if (!monochrome) {
    // A colour image is shown as it was acquired: its luminance over the samples' full range
    // (a colour file's window, if any, is not for its luminance).
    const double full = static_cast<double>(mask);
    s.window_center = 0.5 * full + 0.5;
    s.window_width = full + 1.0;
  } else {
    // DCMTK's findAndGet* set the value to 0 when the tag is absent: read into temporaries.
    Float64 slope = 1.0, intercept = 0.0, v = 0.0;
    if (ds->findAndGetFloat64(DCM_RescaleSlope, v).good() && v != 0.0 && std::isfinite(v)) slope = v;
    if (ds->findAndGetFloat64(DCM_RescaleIntercept, v).good() && std::isfinite(v)) intercept = v;
    for (double& x : values) x = x * slope + intercept;
    Float64 center = 0.0, width = 0.0;
    if (ds->findAndGetFloat64(DCM_WindowCenter, center).good() &&
        ds->findAndGetFloat64(DCM_WindowWidth, width).good() && width >= 1.0) {
      s.window_center = center;
      s.window_width = width;
    } else {
      const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
      s.window_center = 0.5 * (*lo + *hi);
      s.window_width = std::max(1.0, *hi - *lo);
    }
  }
  // The DICOM linear window (PS3.3 C.11.2.1.2).
  const double c = s.window_center, w = s.window_width;
  s.gray.resize(n);
  const bool invert = colour == Colour::kMonochrome1;
  for (std::size_t k = 0; k < n; ++k) {
    double g = w <= 1.0 ? (values[k] <= c - 0.5 ? 0.0 : 1.0) : ((values[k] - (c - 0.5)) / (w - 1.0) + 0.5);
    g = std::clamp(g, 0.0, 1.0);
    if (invert) g = 1.0 - g;
    s.gray[k] = static_cast<std::uint8_t>(std::lround(g * 255.0));
  }
  return s;
}

}  // namespace needlelab
