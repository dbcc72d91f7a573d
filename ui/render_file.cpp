#include "render_file.h"

#include <QBuffer>
#include <QFileInfo>
#include <QImage>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSvgGenerator>
#include <cmath>
#include <exception>
#include <memory>

#include "io/atomic_file.h"

namespace needlelab::ui {

bool saveBytes(const QString& file, const QByteArray& bytes, QString* error) {
  try {
    writeFileAtomically(
        file.toStdString(),
        std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
    return true;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
}

QByteArray pngBytes(const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) return {};
  return bytes;
}

bool renderToFile(const QString& file, QSize size, const std::function<void(QPainter&)>& paint,
                  QString* error, const RenderOptions& options) {
  const QString suffix = QFileInfo(file).suffix().toLower();
  QByteArray bytes;
  bool painted = false;
  if (suffix == "png") {
    QImage image((QSizeF(size) * options.png_pixel_ratio).toSize(), QImage::Format_ARGB32);
    image.fill(options.png_background ? Qt::white : Qt::transparent);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    // An explicit scale, not the image's device pixel ratio: Qt ignores a ratio below 1.
    p.scale(options.png_pixel_ratio, options.png_pixel_ratio);
    paint(p);
    p.end();
    if (options.png_dpi > 0.0) {
      const int per_metre = static_cast<int>(std::lround(options.png_dpi / 0.0254));
      image.setDotsPerMeterX(per_metre);
      image.setDotsPerMeterY(per_metre);
    }
    bytes = pngBytes(image);
    painted = !bytes.isEmpty();
  } else if (suffix == "svg" || suffix == "pdf") {
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    std::unique_ptr<QPaintDevice> device;
    if (suffix == "svg") {
      auto svg = std::make_unique<QSvgGenerator>();
      svg->setOutputDevice(&buffer);
      svg->setSize(size);
      svg->setViewBox(QRect(QPoint(0, 0), size));
      if (options.svg_resolution > 0) svg->setResolution(options.svg_resolution);
      svg->setTitle(options.title);
      device = std::move(svg);
    } else {
      auto pdf = std::make_unique<QPdfWriter>(&buffer);
      pdf->setPageSize(QPageSize(QSizeF(size) * (72.0 / options.pdf_resolution), QPageSize::Point));
      pdf->setResolution(static_cast<int>(options.pdf_resolution));
      pdf->setPageMargins(QMarginsF(0, 0, 0, 0));
      device = std::move(pdf);
    }
    QPainter p;
    painted = p.begin(device.get());
    if (painted) {
      paint(p);
      p.end();
    }
    device.reset();  // the generator finishes its document into the buffer
  } else {
    if (error) *error = file + ": unknown format '" + suffix + "' (use .png, .svg or .pdf)";
    return false;
  }
  if (!painted) {
    if (error) *error = file + ": could not be painted";
    return false;
  }
  return saveBytes(file, bytes, error);
}

}  // namespace needlelab::ui
