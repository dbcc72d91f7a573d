#include <QCoreApplication>
#include <QRegularExpression>
#include <cmath>

#include "plot/plot.h"

namespace needlelab::ui {

namespace {

/// The figure's problems in words, translated as the window speaks (the command line installs
/// no translator: English there).
struct FigureOptionsText {
  Q_DECLARE_TR_FUNCTIONS(FigureOptions)
};
constexpr double kMmPerInch = 25.4;
QString number(double v) { return QString::number(v, 'g', 6); }
}  // namespace

FigureOptions FigureOptions::paperFigure() {
  FigureOptions f;
  f.unit = Unit::kMillimetres;
  f.size = {180.0, 120.0};
  f.dpi = 300.0;
  f.font_pt = 8.0;
  return f;
}

QSizeF FigureOptions::inches() const {
  if (unit == Unit::kMillimetres) return size / kMmPerInch;
  return size / dpi;
}

QSize FigureOptions::units() const { return (inches() * kFigureUnitsPerInch).toSize(); }

QSize FigureOptions::pngPixels() const {
  return (QSizeF(units()) * (dpi / kFigureUnitsPerInch)).toSize();
}

QString FigureOptions::problem() const {
  if (!(dpi >= kMinDpi && dpi <= kMaxDpi)) {
    return FigureOptionsText::tr("resolution %1 DPI: must be in %2–%3").arg(number(dpi), number(kMinDpi), number(kMaxDpi));
  }
  if (!(font_pt >= kMinFontPt && font_pt <= kMaxFontPt)) {
    return FigureOptionsText::tr("font size %1 pt: must be in %2–%3").arg(number(font_pt), number(kMinFontPt), number(kMaxFontPt));
  }
  const QSizeF in = inches();
  const double min_in = 20.0 / kMmPerInch, max_in = kMaxSideMm / kMmPerInch;
  if (!(in.width() >= min_in && in.height() >= min_in && in.width() <= max_in && in.height() <= max_in)) {
    return FigureOptionsText::tr("size %1 × %2 mm: each side must be in 20–%3 mm")
        .arg(number(in.width() * kMmPerInch), number(in.height() * kMmPerInch), number(kMaxSideMm));
  }
  // Qt paints at most 32767 pixels a side; an ARGB image of 1.5e8 pixels is 600 MB already.
  const QSize px = pngPixels();
  if (px.width() > kMaxPngSidePx || px.height() > kMaxPngSidePx ||
      static_cast<double>(px.width()) * px.height() > kMaxPngPixels) {
    return FigureOptionsText::tr("%1 × %2 pixels: too large for one image (at most %3 a side and %4 million; lower the DPI)")
        .arg(px.width())
        .arg(px.height())
        .arg(kMaxPngSidePx)
        .arg(kMaxPngPixels / 1e6, 0, 'f', 0);
  }
  return {};
}

bool parseFigureSize(const QString& text, FigureOptions* options, QString* error) {
  static const QRegularExpression pattern(
      R"(^\s*([0-9]+(?:\.[0-9]+)?)\s*[x×]\s*([0-9]+(?:\.[0-9]+)?)\s*(mm|in|px)?\s*$)",
      QRegularExpression::CaseInsensitiveOption);
  const QRegularExpressionMatch m = pattern.match(text);
  if (!m.hasMatch()) {
    if (error) *error = QString("size '%1': give WxH in pixels (900x600), mm (180x120mm) or inches (7x5in)").arg(text);
    return false;
  }
  const double w = m.captured(1).toDouble(), h = m.captured(2).toDouble();
  const QString unit = m.captured(3).toLower();
  if (unit == "mm") {
    options->unit = FigureOptions::Unit::kMillimetres;
    options->size = {w, h};
  } else if (unit == "in") {
    options->unit = FigureOptions::Unit::kMillimetres;
    options->size = QSizeF(w, h) * kMmPerInch;
  } else {
    options->unit = FigureOptions::Unit::kPixels;
    options->size = {w, h};
  }
  return true;
}

}  // namespace needlelab::ui
