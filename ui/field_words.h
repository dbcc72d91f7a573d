#pragma once

#include <QString>
#include <optional>
#include <string>

namespace needlelab {
struct Phantom;
}

namespace needlelab::ui {

/// Validation's message about a refused value, in the words the editors show: the field by
/// its label and unit instead of its path in files, a layer and a target by their names.
///
///   "layers[4].mu_pa: 2e+07 is outside [0, 10000000] Pa (soft tissue and gels: 0 to 10 MPa)
///    (layer 'prostate')"
///   → "prostate: μ must be ≤ 1e7 Pa (got 2e7 Pa; soft tissue and gels: 0 to 10 MPa)"
///   "controller.horizon_mm: 300 is outside [0.001, 200] mm"
///   → "Prediction horizon must be ≤ 200 mm (got 300 mm)"
///
/// `refusal` is what validateScene, validateTargets, validateBackground or
/// validateControllerSettings said; `phantom` names the layers and targets (nullptr: "layer 5",
/// "target 3" by position). Field keys inside the reason ("smaller than outer_diameter_mm")
/// become labels too. A path that has no words (a field without a row in the tables) stays
/// as it is.
[[nodiscard]] QString refusalInWords(const std::string& refusal, const Phantom* phantom = nullptr);

/// A reason of the core without a field's path (a campaign's variation, a sensor's spec, as
/// core/refusal_words.h lists them) in the window's language: "'mu:-1': the coefficient of
/// variation '-1' must be a finite decimal number >= 0" → "„mu:-1“: der Variationskoeffizient
/// „-1“ muss eine endliche Dezimalzahl ≥ 0 sein". Unchanged in English and when no pattern
/// made it.
[[nodiscard]] QString reasonInWords(const std::string& reason);

/// What is wrong with a controller named as the command line takes it ("mech*5000"), in the
/// window's language: the name refused, or the setting it makes out of range, by its label
/// ("mech*5000: Modulfaktor des Modells muss ≤ 1000 × sein (eingegeben: 5000 ×)"); empty when nothing.
[[nodiscard]] QString controllerNameProblem(const std::string& name);

/// What was typed into the field at `path` ("layers[4].alpha", "controller.seed") is not a
/// number: "prostate: α must be a number (got 'abc')".
[[nodiscard]] QString notANumberInWords(const std::string& path, const QString& typed,
                                        const Phantom* phantom = nullptr);

/// A number in an editor's text: the window's decimal point ("0,5" in German), no group
/// separators, `precision` significant digits (QString::number's 'g').
[[nodiscard]] QString editableNumber(double v, int precision = 6);
/// A number as typed into an editor: in the window's locale ("0,5" in German) or as files
/// write it ("0.5"), never with group separators; nullopt for anything else, NaN and
/// infinities included.
[[nodiscard]] std::optional<double> typedNumber(const QString& text);

}  // namespace needlelab::ui
