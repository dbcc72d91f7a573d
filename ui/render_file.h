#pragma once

// Every picture and document the window or the command line writes (charts, the slice,
// screenshots, the plan report) is painted into memory and written through the atomic
// writer (core/io/atomic_file.h): the file is either the old one or the complete new one,
// and a full disk or a refused path is an error naming the file and the system's reason.

#include <QByteArray>
#include <QSize>
#include <QString>
#include <functional>

class QImage;
class QPainter;

namespace needlelab::ui {

/// Writes bytes to `file` atomically; false with "file: reason" in `error`.
bool saveBytes(const QString& file, const QByteArray& bytes, QString* error);

/// A QImage as PNG bytes (empty if it cannot be encoded).
[[nodiscard]] QByteArray pngBytes(const QImage& image);

/// How renderToFile lays out a picture of `size` logical pixels.
struct RenderOptions {
  double png_pixel_ratio = 1.0;  ///< Device pixels per logical pixel of a PNG.
  int svg_resolution = 0;        ///< DPI of an SVG (0: QSvgGenerator's default).
  QString title;                 ///< SVG title.
  double pdf_resolution = 72.0;  ///< Logical pixels per inch of a PDF page (72: a pixel is a point).
  double png_dpi = 0.0;          ///< The PNG's resolution in its header (0: Qt's default).
  bool png_background = true;    ///< A white PNG under the picture; false: transparent.
};

/// Paints a picture of `size` with `paint` into PNG, SVG or PDF bytes, chosen by the file's
/// suffix, and writes it with saveBytes. False with the reason (an unknown suffix, a
/// painter that could not start, the system's write error) in `error`.
bool renderToFile(const QString& file, QSize size, const std::function<void(QPainter&)>& paint,
                  QString* error, const RenderOptions& options = {});

}  // namespace needlelab::ui
