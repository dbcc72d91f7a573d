#include "dialogs.h"

#include <QFileDialog>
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

QString Dialogs::saveFile(QWidget* parent, const QString& title, const QString& suggested,
                          const QString& filters) {
  QString selected = filters.section(";;", 0, 0);
  const QString file = pickSaveFile(parent, title, suggested, filters, &selected);
  return withFilterSuffix(file, selected);
}

}  // namespace needlelab::ui
