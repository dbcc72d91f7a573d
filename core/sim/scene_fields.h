#pragma once

#include <span>
#include <string>
#include <variant>

#include "sim/scene.h"

namespace needlelab {

/// How a phantom file keeps a field.
enum class InFile {
  kRequired,  ///< Always written; a file without it is refused.
  kOptional,  ///< Always written; absent: the field's default.
  /// Written only when it differs from its default; absent: the default. Files with the
  /// default still open in the NeedleLab before the field: a field added later takes this.
  kWhenSet,
};

/// One field of a record R of the scene (a layer, the needle, the template, the bevel, the
/// tissue model, the solver): its key in phantom files, Python and messages ("layers[2].mu_pa:
/// ..."), a label, unit and help for people (the phantom editor), how files keep it and its
/// range.
template <class R>
struct RecordField {
  using Member = std::variant<double R::*, int R::*, bool R::*, std::string R::*>;
  const char* key;
  const char* label;
  const char* unit;  ///< "" when dimensionless.
  const char* help;
  Member member;
  InFile in_file;
  /// The range validateScene checks (a kRanges entry), or nullptr where the valid values
  /// depend on other fields (those checks are written out in validateScene).
  const ScalarRange* range;
};

// Every field of each record, in a stable order (the editor's and the files' order). Adding a
// field to one of these records means adding its row (sim/scene_fields.cpp): the phantom
// file, the range check, the phantom editor and Python follow.
[[nodiscard]] std::span<const RecordField<Layer>> layerFields();
[[nodiscard]] std::span<const RecordField<NeedleParams>> needleFields();
[[nodiscard]] std::span<const RecordField<TemplateParams>> templateFields();
[[nodiscard]] std::span<const RecordField<BevelParams>> bevelFields();
/// TissueParams but its layers.
[[nodiscard]] std::span<const RecordField<TissueParams>> tissueModelFields();
[[nodiscard]] std::span<const RecordField<SolverParams>> solverFields();

}  // namespace needlelab
