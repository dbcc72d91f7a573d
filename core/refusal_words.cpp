#include "refusal_words.h"

#include <algorithm>
#include <string_view>

namespace needlelab {

std::vector<const char*> refusalWords() {
  std::vector<const char*> out;
  for (const auto& list : {sceneRefusalWords(), phantomRefusalWords(), settingsRefusalWords(),
                           controllerNameRefusalWords(), sensorRefusalWords(), targetSensorRefusalWords(),
                           variationRefusalWords()}) {
    for (const char* s : list) {
      if (*s && std::none_of(out.begin(), out.end(), [&](const char* o) { return std::string_view(o) == s; })) {
        out.push_back(s);
      }
    }
  }
  return out;
}

}  // namespace needlelab
