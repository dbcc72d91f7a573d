#pragma once

// DICOM slices as background images (DCMTK): uncompressed 8- and 16-bit monochrome.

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

/// A DICOM slice windowed to 8-bit grey (0 black, 255 white), rows from the top.
struct DicomSlice {
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;   ///< width × height, row-major.
  bool has_spacing = false;         ///< PixelSpacing, else ImagerPixelSpacing was there.
  std::array<double, 2> spacing_mm{1.0, 1.0};  ///< Along columns (x) and rows (y).
  double window_center = 0.0, window_width = 0.0;  ///< The file's, else the pixel range's.
  int bits_allocated = 0;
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

/// Reads a monochrome slice (MONOCHROME1 or 2, 8 or 16 bits, signed or not, uncompressed),
/// applying Rescale Slope/Intercept and the default window (WindowCenter/WindowWidth, else
/// the pixel range). Throws ImageError naming the file and the reason; an image beyond
/// kMaxImagePixels is refused from its header, before its pixel data are read.
[[nodiscard]] DicomSlice loadDicomSlice(const std::filesystem::path& file);

}  // namespace needlelab
