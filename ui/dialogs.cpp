#include "dialogs.h"

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QInputDialog>
#include <QSpinBox>
#include <QFileInfo>
#include <QMessageBox>
#include <QRegularExpression>

#include "plot/plot.h"

namespace needlelab::ui {

namespace {
/// The dialogs' words, translated as the window speaks.
struct DialogsText {
  Q_DECLARE_TR_FUNCTIONS(Dialogs)
};
}  // namespace

namespace {
/// The suffixes of filters: "PNG image (*.png *.PNG)" → png, PNG.
QStringList filterSuffixes(const QString& filters) {
  QStringList suffixes;
  static const QRegularExpression pattern(R"(\*\.([A-Za-z0-9]+))");
  for (auto it = pattern.globalMatch(filters); it.hasNext();) suffixes << it.next().captured(1);
  return suffixes;
}
bool hasSuffix(const QString& file, const QStringList& suffixes) {
  const QString suffix = QFileInfo(file).suffix();
  for (const QString& s : suffixes) {
    if (suffix.compare(s, Qt::CaseInsensitive) == 0) return true;
  }
  return false;
}
}  // namespace

QString withFilterSuffix(const QString& file, const QString& selected_filter, const QString& offered) {
  if (file.isEmpty()) return file;
  const QStringList suffixes = filterSuffixes(selected_filter);
  if (suffixes.isEmpty() || hasSuffix(file, suffixes) || hasSuffix(file, filterSuffixes(offered))) return file;
  return file + "." + suffixes.front();
}

bool Dialogs::chooseFigure(QWidget* parent, const QString& title, FigureOptions* options) {
  QDialog d(parent);
  d.setWindowTitle(title);
  auto* form = new QFormLayout(&d);
  auto* unit = new QComboBox;
  unit->addItem(DialogsText::tr("mm"), static_cast<int>(FigureOptions::Unit::kMillimetres));
  unit->addItem(DialogsText::tr("px"), static_cast<int>(FigureOptions::Unit::kPixels));
  unit->setCurrentIndex(options->unit == FigureOptions::Unit::kMillimetres ? 0 : 1);
  auto* w = new QDoubleSpinBox;
  auto* h = new QDoubleSpinBox;
  for (QDoubleSpinBox* b : {w, h}) {
    b->setDecimals(1);
    b->setRange(1.0, 20000.0);
  }
  w->setValue(options->size.width());
  h->setValue(options->size.height());
  auto* size_row = new QHBoxLayout;
  size_row->addWidget(w);
  size_row->addWidget(new QLabel(DialogsText::tr("×")));
  size_row->addWidget(h);
  size_row->addWidget(unit);
  form->addRow(DialogsText::tr("Size"), size_row);
  auto* dpi = new QDoubleSpinBox;
  dpi->setDecimals(0);
  dpi->setRange(FigureOptions::kMinDpi, FigureOptions::kMaxDpi);
  dpi->setValue(options->dpi);
  dpi->setSuffix(" DPI");
  dpi->setToolTip(DialogsText::tr("Pixels per inch of a PNG (and of a size given in px); SVG and PDF carry the size itself"));
  form->addRow(DialogsText::tr("Resolution"), dpi);
  auto* font = new QDoubleSpinBox;
  font->setDecimals(1);
  font->setSingleStep(0.5);
  font->setRange(FigureOptions::kMinFontPt, FigureOptions::kMaxFontPt);
  font->setValue(options->font_pt);
  font->setSuffix(" pt");
  form->addRow(DialogsText::tr("Type size"), font);
  auto* legend = new QCheckBox(DialogsText::tr("Legend under the chart (every name whole)"));
  legend->setChecked(options->legend);
  form->addRow(legend);
  auto* background = new QCheckBox(DialogsText::tr("White background (off: transparent PNG and SVG)"));
  background->setChecked(options->background);
  form->addRow(background);
  auto* pixels = new QLabel;
  form->addRow(DialogsText::tr("Figure"), pixels);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  // What the figure will be, and why not when it cannot: said under the fields as they change.
  FigureOptions chosen = *options;
  auto update = [&] {
    chosen.size = {w->value(), h->value()};
    chosen.unit = static_cast<FigureOptions::Unit>(unit->currentData().toInt());
    chosen.dpi = dpi->value();
    chosen.font_pt = font->value();
    chosen.legend = legend->isChecked();
    chosen.background = background->isChecked();
    const QString why = chosen.problem();
    const QSize px = chosen.pngPixels();
    const QSizeF mm = chosen.inches() * 25.4;
    pixels->setText(why.isEmpty() ? DialogsText::tr("PNG %1 × %2 pixels; SVG and PDF %3 × %4 mm")
                                        .arg(px.width())
                                        .arg(px.height())
                                        .arg(QLocale().toString(mm.width(), 'f', 0),
                                             QLocale().toString(mm.height(), 'f', 0))
                                  : "⚠ " + why);
    buttons->button(QDialogButtonBox::Ok)->setEnabled(why.isEmpty());
  };
  for (QDoubleSpinBox* b : {w, h, dpi, font}) QObject::connect(b, &QDoubleSpinBox::valueChanged, &d, update);
  QObject::connect(unit, &QComboBox::currentIndexChanged, &d, [&] {
    // The same figure in the other unit.
    const QSizeF in = chosen.inches();
    const bool mm = unit->currentData().toInt() == static_cast<int>(FigureOptions::Unit::kMillimetres);
    const QSizeF shown = mm ? in * 25.4 : in * dpi->value();
    w->setValue(shown.width());
    h->setValue(shown.height());
    update();
  });
  QObject::connect(legend, &QCheckBox::toggled, &d, update);
  QObject::connect(background, &QCheckBox::toggled, &d, update);
  update();
  QObject::connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
  form->addRow(buttons);
  if (d.exec() != QDialog::Accepted) return false;
  *options = chosen;
  return true;
}

QString Dialogs::openFile(QWidget* parent, const QString& title, const QString& filters) {
  return QFileDialog::getOpenFileName(parent, title, {}, filters);
}

QString Dialogs::pickSaveFile(QWidget* parent, const QString& title, const QString& suggested,
                              const QString& filters, QString* selected_filter) {
  return QFileDialog::getSaveFileName(parent, title, suggested, filters, selected_filter);
}

Dialogs::Answer Dialogs::askToSave(QWidget* parent, const QString& question) {
  switch (QMessageBox::question(parent, "NeedleLab", question,
                                QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel)) {
    case QMessageBox::Save: return Answer::kSave;
    case QMessageBox::Discard: return Answer::kDiscard;
    default: return Answer::kCancel;
  }
}

bool Dialogs::confirm(QWidget* parent, const QString& title, const QString& question) {
  return QMessageBox::question(parent, title, question) == QMessageBox::Yes;
}

void Dialogs::warn(QWidget* parent, const QString& title, const QString& text) {
  QMessageBox::warning(parent, title, text);
}

void Dialogs::inform(QWidget* parent, const QString& title, const QString& text) {
  QMessageBox box(QMessageBox::Information, title, text, QMessageBox::Ok, parent);
  box.setTextFormat(Qt::RichText);
  box.exec();
}

bool Dialogs::askNumber(QWidget* parent, const QString& title, const QString& label, double suggested,
                        double min, double max, double* value) {
  bool ok = false;
  const double v = QInputDialog::getDouble(parent, title, label, suggested, min, max, 2, &ok);
  if (ok && value) *value = v;
  return ok;
}

QSize Dialogs::chooseSize(QWidget* parent, const QString& title, QSize suggested) {
  QDialog d(parent);
  d.setWindowTitle(title);
  auto* form = new QFormLayout(&d);
  auto* w = new QSpinBox;
  auto* h = new QSpinBox;
  for (QSpinBox* b : {w, h}) {
    b->setRange(100, 8000);
    b->setSuffix(" px");
  }
  w->setValue(suggested.width());
  h->setValue(suggested.height());
  w->setToolTip(DialogsText::tr("Width of the image (PNG is written at twice this many pixels for sharp print)"));
  form->addRow(DialogsText::tr("Width"), w);
  form->addRow(DialogsText::tr("Height"), h);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
  form->addRow(buttons);
  return d.exec() == QDialog::Accepted ? QSize(w->value(), h->value()) : QSize();
}

QString Dialogs::saveFile(QWidget* parent, const QString& title, const QString& suggested,
                          const QString& filters) {
  QString selected = filters.section(";;", 0, 0);
  const QString file = pickSaveFile(parent, title, suggested, filters, &selected);
  const QString named = withFilterSuffix(file, selected, filters);
  // The file dialog asked about the name typed; with the suffix added it names another file.
  if (named != file && QFileInfo::exists(named) &&
      !confirm(parent, title, DialogsText::tr("%1 already exists. Replace it?").arg(QFileInfo(named).fileName()))) {
    return {};
  }
  return named;
}

}  // namespace needlelab::ui
