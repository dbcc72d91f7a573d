#include "dialogs.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QInputDialog>
#include <QSpinBox>
#include <QFileInfo>
#include <QMessageBox>
#include <QRegularExpression>

namespace needlelab::ui {

QString withFilterSuffix(const QString& file, const QString& selected_filter) {
  if (file.isEmpty()) return file;
  // The suffixes of the filter: "PNG image (*.png *.PNG)" → png, PNG.
  QStringList suffixes;
  const QRegularExpression pattern(R"(\*\.([A-Za-z0-9]+))");
  for (auto it = pattern.globalMatch(selected_filter); it.hasNext();) suffixes << it.next().captured(1);
  if (suffixes.isEmpty()) return file;
  const QString suffix = QFileInfo(file).suffix();
  for (const QString& s : suffixes) {
    if (suffix.compare(s, Qt::CaseInsensitive) == 0) return file;
  }
  return file + "." + suffixes.front();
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
  w->setToolTip("Width of the image (PNG is written at twice this many pixels for sharp print)");
  form->addRow("Width", w);
  form->addRow("Height", h);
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
  const QString named = withFilterSuffix(file, selected);
  // The file dialog asked about the name typed; with the suffix added it names another file.
  if (named != file && QFileInfo::exists(named) &&
      !confirm(parent, title, QFileInfo(named).fileName() + " already exists. Replace it?")) {
    return {};
  }
  return named;
}

}  // namespace needlelab::ui
