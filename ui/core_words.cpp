#include "core_words.h"

#include <QCoreApplication>

namespace needlelab::ui {

QString coreWord(const char* source) {
  if (source == nullptr || *source == '\0') return {};
  return QCoreApplication::translate("CoreWords", source);
}

}  // namespace needlelab::ui
