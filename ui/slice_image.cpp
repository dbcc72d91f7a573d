#include "slice_image.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QImageReader>

#include "io/dicom_image.h"

namespace needlelab::ui {

namespace {
/// The image's problems in words, translated as the window speaks.
struct SliceImageText {
  Q_DECLARE_TR_FUNCTIONS(SliceImage)
};
}  // namespace

bool loadSliceImage(const QString& file, LoadedSliceImage& out, QString* error, int frame) {
  out = {};
  if (!QFileInfo(file).isFile()) {
    if (error) *error = SliceImageText::tr("%1: no such file").arg(file);
    return false;
  }
  if (looksLikeDicom(file.toStdString())) {
    try {
      const DicomSlice s = loadDicomSlice(file.toStdString(), frame);
      QImage image(s.width, s.height, QImage::Format_Grayscale8);
      for (int r = 0; r < s.height; ++r) {
        std::copy_n(s.gray.data() + static_cast<std::size_t>(r) * s.width, s.width, image.scanLine(r));
      }
      out.image = image;
      out.from_dicom = true;
      out.dicom_has_spacing = s.has_spacing;
      out.dicom_spacing_mm = s.spacing_mm;
      out.frames = s.frames;
      return true;
    } catch (const std::exception& e) {
      if (error) *error = e.what();
      return false;
    }
  }
  if (frame != 0) {
    if (error) *error = SliceImageText::tr("%1: frame %2 asked for, but a PNG or JPEG has only frame 0").arg(file, QString::number(frame));
    return false;
  }
  QImageReader reader(file);
  reader.setAutoTransform(true);  // a phone's photograph of a gel phantom, upright
  // The size from the header, before decoding: the same pixel limit as DICOM's. Qt's own
  // allocation limit (MiB of the decoded image) is set to match it for formats whose header
  // gives no size, at 4 bytes a pixel.
  if (const QSize size = reader.size(); size.isValid()) {
    if (const std::string why = imageSizeProblem(size.width(), size.height()); !why.empty()) {
      if (error) *error = file + ": " + QString::fromStdString(why);
      return false;
    }
  }
  reader.setAllocationLimit(static_cast<int>(kMaxImagePixels * 4 / (1 << 20)) + 1);
  const QImage image = reader.read();
  if (image.isNull()) {
    if (error) *error = SliceImageText::tr("%1: cannot read the image (%2)").arg(file, reader.errorString());
    return false;
  }
  out.image = image;
  return true;
}

std::array<double, 2> effectiveSpacing(const BackgroundImage& b, const LoadedSliceImage& loaded) {
  if (b.has_spacing || !loaded.dicom_has_spacing) return b.pixel_spacing_mm;
  return loaded.dicom_spacing_mm;
}

}  // namespace needlelab::ui
