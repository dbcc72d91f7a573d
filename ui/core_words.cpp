#include "core_words.h"

#include <QCoreApplication>
#include <QLocale>

namespace needlelab::ui {

QString coreWord(const char* source) {
  if (source == nullptr || *source == '\0') return {};
  return QCoreApplication::translate("CoreWords", source);
}

namespace {
std::string translated(const char* source) { return coreWord(source).toStdString(); }
std::string localNumber(double v, int decimals) {
  return (decimals < 0 ? QLocale().toString(v, 'g', QLocale::FloatingPointShortest)
                       : QLocale().toString(v, 'f', decimals))
      .toStdString();
}
}  // namespace

const Words& windowWords() {
  static const Words words{&translated, &localNumber};
  return words;
}

}  // namespace needlelab::ui
