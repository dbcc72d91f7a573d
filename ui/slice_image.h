#pragma once

#include <QImage>
#include <QString>
#include <array>

#include "phantom/phantom.h"

namespace needlelab::ui {

/// A background image as the slice draws it: the picture, and the spacing in force (the
/// phantom's, else a DICOM's own).
struct LoadedSliceImage {
  QImage image;
  bool from_dicom = false;
  bool dicom_has_spacing = false;
  std::array<double, 2> dicom_spacing_mm{1.0, 1.0};
  int frames = 1;  ///< How many frames the file has (a multi-frame DICOM's; else 1).
};

/// Reads PNG or JPEG (Qt) or frame `frame` of a DICOM (DCMTK, by its "DICM" signature); false
/// with a message naming the file and the reason (a PNG or JPEG has only frame 0).
bool loadSliceImage(const QString& file, LoadedSliceImage& out, QString* error, int frame = 0);

/// The spacing that places the image: the background's own when set, else the DICOM's.
[[nodiscard]] std::array<double, 2> effectiveSpacing(const BackgroundImage& b, const LoadedSliceImage& loaded);

}  // namespace needlelab::ui
