#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "words.h"

namespace needlelab {

// The sentences the validators the window's editors and pick lists meet refuse a value with, as patterns:
// %1, %2, … stand for the values ("%1 mm lies outside the tissue (tissue spans 0 to %2 mm)").
// A refusal stays one English sentence after the field's path, as files and the command line
// show it ("targets[2].depth_mm: target 9 at 120 mm lies outside the tissue (…)"); each
// validator builds its reasons from these very patterns (refusal, below), so the window can find
// the pattern a reason was made from and say it in its language (ui's refusalInWords). A
// value in quotes is text as the user typed it ("'%1' is given twice"); a pattern's last value
// after ": " is itself a reason ("sensor '%1': %2"); others are numbers or lists. Ranges ("… is outside [a, b] mm (why)")
// are said by the window from their numbers; their whys are the ranges' own texts.

/// validateScene (sim/scene.cpp), and the whys of the ranges it writes out itself.
[[nodiscard]] std::vector<const char*> sceneRefusalWords();
/// validateTargets and validateBackground (phantom/phantom.cpp), and the targets' range why.
[[nodiscard]] std::vector<const char*> phantomRefusalWords();
/// checkControllerSettings and the input and output selections (control/settings.cpp).
[[nodiscard]] std::vector<const char*> settingsRefusalWords();
/// controllerByName (control/registry.cpp).
[[nodiscard]] std::vector<const char*> controllerNameRefusalWords();
/// validateSensorSpec (control/sensor.cpp).
[[nodiscard]] std::vector<const char*> sensorRefusalWords();
/// validateTargetSensorSpec (control/target_sensor.cpp).
[[nodiscard]] std::vector<const char*> targetSensorRefusalWords();

/// parseVariation (study/variation.cpp), a campaign's variation.
[[nodiscard]] std::vector<const char*> variationRefusalWords();

/// All of the above, in that order, each once.
[[nodiscard]] std::vector<const char*> refusalWords();

/// A refusal's reason in English: `pattern` (an entry of one of the lists above) with its
/// values filled in. Every validator builds its reasons with it (inline: the lists' file holds
/// every validator's list, which a build of the model alone does not link).
[[nodiscard]] inline std::string refusal(const char* pattern, std::initializer_list<std::string> values = {}) {
  return Words{}.say(pattern, values);
}

}  // namespace needlelab
