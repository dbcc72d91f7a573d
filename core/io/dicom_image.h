#pragma once

// DICOM slices as background images (DCMTK): 8- and 16-bit monochrome, RGB and YBR, uncompressed
// or JPEG, JPEG-LS or RLE compressed, one frame of a multi-frame file.

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace needlelab {

/// A slice image that cannot be used; what() names the file and the reason.
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A DICOM slice windowed to 8-bit grey (0 black, 255 white), rows from the top; a colour
/// image is its luminance.
struct DicomSlice {
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;   ///< width × height, row-major.
  /// PixelSpacing, else ImagerPixelSpacing, else an ultrasound region calibrated in cm.
  bool has_spacing = false;
  std::string spacing_source;       ///< The attribute the spacing came from; empty if none.
  std::array<double, 2> spacing_mm{1.0, 1.0};  ///< Along columns (x) and rows (y).
  double window_center = 0.0, window_width = 0.0;  ///< The file's, else the pixel range's.
  int bits_allocated = 0;
  int frame = 0, frames = 1;        ///< The frame read (from 0) and how many the file has.
  std::string photometric;          ///< After decoding (the JPEG decoder turns YBR into RGB).
  std::string transfer_syntax;      ///< The file's, by name.
};

/// The largest slice image NeedleLab decodes, in pixels, for every format (DICOM Rows ×
/// Columns × frames, PNG and JPEG width × height): 8192 × 8192. It is checked from the
/// file's header before any pixel is decoded, so that a small compressed file cannot make
/// NeedleLab allocate gigabytes (a 20000 × 20000 deflated DICOM is 389 KB).
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{8192} * 8192;

/// Empty if an image of `width` × `height` pixels and `frames` frames may be decoded, else
/// the reason, naming the size and the limit ("20000 × 20000 pixels, more than …").
[[nodiscard]] std::string imageSizeProblem(std::int64_t width, std::int64_t height,
                                           std::int64_t frames = 1);

/// Whether the file starts like a DICOM Part 10 file ("DICM" after the 128-byte preamble).
[[nodiscard]] bool looksLikeDicom(const std::filesystem::path& file);

/// Reads frame `frame` (from 0) of a slice: MONOCHROME1 or 2 (8 or 16 bits, signed or not),
/// applying Rescale Slope/Intercept and the default window (WindowCenter/WindowWidth, else the
/// pixel range); RGB, YBR_FULL or YBR_FULL_422 as their luminance (Rec. 601) over the samples'
/// full range. Pixel data compressed with JPEG (baseline, extended, lossless), JPEG-LS or RLE
/// are decoded with DCMTK's codecs. Throws ImageError naming the file and the reason: another
/// compression (JPEG 2000) by its transfer syntax, a frame the file does not have, a colour
/// model not listed; an image beyond kMaxImagePixels is refused from its header, before its
/// pixel data are read.
[[nodiscard]] DicomSlice loadDicomSlice(const std::filesystem::path& file, int frame = 0);

}  // namespace needlelab
