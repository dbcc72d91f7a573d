#pragma once

#include <QString>
#include <span>

#include "words.h"

namespace needlelab::ui {

/// A word of the core's registries (a setting's or a phantom field's label, unit and help, a
/// controller kind's name and summary, a choice's help) as the window speaks: its translation
/// in the context "CoreWords", or `source` itself when there is none (English). The core keeps
/// these strings in English and knows no Qt; lupdate finds them in ui/core_words_list.cpp.
[[nodiscard]] QString coreWord(const char* source);

/// The core's sentences in the window's language (coreWord) with its locale's numbers
/// (QLocale: "9,8" in German): for run and controller names, stop reasons, plan warnings.
[[nodiscard]] const Words& windowWords();

/// Every registry string the translations know, once each, in the registries' order: the list
/// ui/core_words_list.cpp holds (written by `bash .ci/core-words`; a test in ui_test fails when
/// a registry has a string it lacks).
[[nodiscard]] std::span<const char* const> coreWordSources();

}  // namespace needlelab::ui
