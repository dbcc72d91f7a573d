#include "field_words.h"

#include <QCoreApplication>
#include <QLocale>
#include <QRegularExpression>
#include <QStringList>
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "control/registry.h"
#include "control/settings.h"
#include "core_words.h"
#include "io/numbers.h"
#include "phantom/phantom.h"
#include "refusal_words.h"
#include "sim/scene_fields.h"

namespace needlelab::ui {

namespace {

struct FieldWords {
  Q_DECLARE_TR_FUNCTIONS(FieldWords)
};

/// A field as people read it: the label its editor shows and its unit ("" when none), in
/// English; label() and unit() say them in the window's language.
struct FieldLabel {
  std::string path;  ///< As validation names it, a layer's or target's index as "[]".
  const char* label_source;
  const char* unit_source;
  [[nodiscard]] QString label() const { return coreWord(label_source); }
  [[nodiscard]] QString unit() const { return coreWord(unit_source); }
};

template <class R>
void addRecord(std::vector<FieldLabel>& out, const char* record,
               std::span<const RecordField<R>> fields) {
  for (const RecordField<R>& f : fields) {
    out.push_back({std::string(record) + f.key, f.label, f.unit});
  }
}

/// The table: every path validation names, with its editor's label. The scene's records and
/// the controller settings come from their field tables (the labels the phantom editor and
/// the controller panel show), the targets as the targets table heads its columns.
const std::vector<FieldLabel>& fieldLabels() {
  static const std::vector<FieldLabel> table = [] {
    std::vector<FieldLabel> t;
    addRecord(t, "layers[].", layerFields());
    addRecord(t, "needle.", needleFields());
    addRecord(t, "template.", templateFields());
    addRecord(t, "bevel.", bevelFields());
    addRecord(t, "tissue_model.", tissueModelFields());
    addRecord(t, "solver.", solverFields());
    for (const SettingField& f : controllerSettingFields()) {
      t.push_back({std::string("controller.") + f.key, f.label, f.unit});
    }
    t.push_back({"targets[]", "", ""});
    t.push_back({"targets[].id", "id", ""});
    t.push_back({"targets[].depth_mm", "x", "mm"});
    t.push_back({"targets[].y_mm", "y", "mm"});
    t.push_back({"background.file", QT_TRANSLATE_NOOP("CoreWords", "slice image file"), ""});
    t.push_back({"background.pixel_spacing_mm[0]",
                 QT_TRANSLATE_NOOP("CoreWords", "slice image pixel spacing (x)"), "mm"});
    t.push_back({"background.pixel_spacing_mm[1]",
                 QT_TRANSLATE_NOOP("CoreWords", "slice image pixel spacing (y)"), "mm"});
    t.push_back({"background.origin_mm[0]", QT_TRANSLATE_NOOP("CoreWords", "slice image origin (x)"), "mm"});
    t.push_back({"background.origin_mm[1]", QT_TRANSLATE_NOOP("CoreWords", "slice image origin (y)"), "mm"});
    return t;
  }();
  return table;
}

/// A path split into what the table is looked up by and the layer or target it names.
struct Path {
  std::string generic;  ///< "layers[].mu_pa"
  std::string record;   ///< "layers[]." (keys in the reason are looked up in it too)
  enum class Of { kNone, kLayer, kTarget } of = Of::kNone;
  int index = -1;
};

Path parsePath(std::string p) {
  Path out;
  // validateScene names the tissue model's stretch clamps "tissue.", files "tissue_model.".
  if (p.rfind("tissue.", 0) == 0) p = "tissue_model." + p.substr(7);
  static const QRegularExpression indexed(R"(^(layers|targets)\[(\d+)\](.*)$)");
  const QRegularExpressionMatch m = indexed.match(QString::fromStdString(p));
  if (m.hasMatch()) {
    out.of = m.captured(1) == "layers" ? Path::Of::kLayer : Path::Of::kTarget;
    out.index = m.captured(2).toInt();
    p = (m.captured(1) + "[]" + m.captured(3)).toStdString();
  }
  out.generic = p;
  const std::size_t dot = p.rfind('.');
  out.record = dot == std::string::npos ? p + "." : p.substr(0, dot + 1);
  return out;
}

const FieldLabel* findLabel(const std::string& generic) {
  for (const FieldLabel& f : fieldLabels()) {
    if (f.path == generic) return &f;
  }
  return nullptr;
}

/// The layer or target the path is about, by name: "prostate", "target 9".
QString subjectOf(const Path& p, const Phantom* phantom) {
  if (p.of == Path::Of::kLayer) {
    if (phantom && p.index < static_cast<int>(phantom->scene.tissue.layers.size()) &&
        !phantom->scene.tissue.layers[p.index].name.empty()) {
      return QString::fromStdString(phantom->scene.tissue.layers[p.index].name);
    }
    return FieldWords::tr("layer %1").arg(p.index + 1);
  }
  if (p.of == Path::Of::kTarget) {
    if (phantom && p.index < static_cast<int>(phantom->targets.size())) {
      return FieldWords::tr("target %1").arg(phantom->targets[p.index].id);
    }
    return FieldWords::tr("target %1").arg(p.index + 1);
  }
  return {};
}

/// "prostate: μ", "template hole pitch", "target 9: y"; empty when the path has no words.
QString headOf(const Path& p, const Phantom* phantom) {
  const FieldLabel* f = findLabel(p.generic);
  if (!f) return {};
  const QString subject = subjectOf(p, phantom);
  const QString label = f->label();
  if (subject.isEmpty()) return label;
  return label.isEmpty() ? subject : subject + ": " + label;
}

/// The shortest text of a number that reads back as it, large and small ones with an
/// exponent: "1e7", "0.25", "1e-6"; with the window's decimal point ("0,25" in German).
QString compact(double v) {
  if (!std::isfinite(v)) return QString::number(v);
  QString s;
  const double a = std::abs(v);
  if (a == 0.0 || (a >= 1e-4 && a < 1e6)) {
    s = QString::number(v, 'g', 15);
  } else {
    for (int digits = 1; digits <= 17; ++digits) {
      s = QString::number(v, 'g', digits);
      if (s.toDouble() == v) break;
    }
  }
  static const QRegularExpression exponent(R"(e\+?(-?)0*(\d))");
  return s.replace(exponent, "e\\1\\2").replace('.', QLocale().decimalPoint());
}

/// Every number in a text the way compact() writes it ("75.500000 mm" → "75.5 mm").
QString tidyNumbers(const QString& text) {
  static const QRegularExpression number(R"((?<![\w.])-?\d+(?:\.\d+)?(?:e[+-]?\d+)?(?![\w.]))");
  QString out;
  qsizetype from = 0;
  for (QRegularExpressionMatchIterator it = number.globalMatch(text); it.hasNext();) {
    const QRegularExpressionMatch m = it.next();
    out += text.mid(from, m.capturedStart() - from);
    bool ok = false;
    const double v = m.captured().toDouble(&ok);
    out += ok ? compact(v) : m.captured();
    from = m.capturedEnd();
  }
  return out + text.mid(from);
}

/// Field keys in the reason by their labels: "smaller than outer_diameter_mm" → "smaller
/// than outer diameter", "set template.enabled" → "set template enabled".
QString keysToLabels(const QString& text, const Path& path) {
  static const QRegularExpression key(R"(\b[a-z][a-z0-9_]*(?:\.[a-z][a-z0-9_]*)*\b)");
  QString out;
  qsizetype from = 0;
  for (QRegularExpressionMatchIterator it = key.globalMatch(text); it.hasNext();) {
    const QRegularExpressionMatch m = it.next();
    const QString word = m.captured();
    if (!word.contains('_') && !word.contains('.')) continue;
    const FieldLabel* f = findLabel(parsePath(word.toStdString()).generic);
    if (!f) f = findLabel(path.record + word.toStdString());
    if (!f || !*f->label_source) continue;
    out += text.mid(from, m.capturedStart() - from) + f->label();
    from = m.capturedEnd();
  }
  return out + text.mid(from);
}

/// A core refusal pattern (refusal_words.h) as a regular expression: its text, with each %N a
/// value, matching a whole reason made from it.
struct ReasonPattern {
  /// What a value is: a nested reason (a pattern's last value after ": ", said the same
  /// way), text the user typed (quoted: kept as typed), or a number or list (numbers tidied).
  enum class Value { kReason, kTyped, kOther };
  const char* source;
  QRegularExpression whole;
  std::vector<int> value_of_group;  ///< The N of %N each capture group holds.
  std::vector<Value> kind_of_group;
  qsizetype prefix_length = 0;   ///< Fixed text before the first value ...
  qsizetype literal_length = 0;  ///< ... and in all: the more, the earlier it is tried.
};

const std::vector<ReasonPattern>& reasonPatterns() {
  static const std::vector<ReasonPattern> patterns = [] {
    std::vector<ReasonPattern> out;
    static const QRegularExpression value(R"(%([1-9]))");
    for (const char* source : refusalWords()) {
      const QString text = QString::fromUtf8(source);
      ReasonPattern p{source, {}, {}, {}, -1, 0};
      QString re = "^";
      qsizetype from = 0;
      for (QRegularExpressionMatchIterator it = value.globalMatch(text); it.hasNext();) {
        const QRegularExpressionMatch m = it.next();
        const QString literal = text.mid(from, m.capturedStart() - from);
        re += QRegularExpression::escape(literal) + "(.*?)";  // a value may be empty ("gaussian:")
        if (p.prefix_length < 0) p.prefix_length = literal.size();
        p.literal_length += literal.size();
        p.value_of_group.push_back(m.captured(1).toInt());
        const bool last = m.capturedEnd() == text.size();
        p.kind_of_group.push_back(literal.endsWith('\'')                 ? ReasonPattern::Value::kTyped
                                  : last && literal.endsWith(QString(": ")) ? ReasonPattern::Value::kReason
                                                                            : ReasonPattern::Value::kOther);
        from = m.capturedEnd();
      }
      re += QRegularExpression::escape(text.mid(from)) + "$";
      if (p.prefix_length < 0) p.prefix_length = text.size();
      p.literal_length += text.size() - from;
      p.whole = QRegularExpression(re);
      out.push_back(std::move(p));
    }
    // "sensor '%1': %2" before "%1 '%2' is not a finite decimal number", which would take
    // "sensor 'gaussian:abc': S 'abc' is not …" as its own with the wrong values.
    std::stable_sort(out.begin(), out.end(), [](const ReasonPattern& a, const ReasonPattern& b) {
      if (a.prefix_length != b.prefix_length) return a.prefix_length > b.prefix_length;
      return a.literal_length > b.literal_length;
    });
    return out;
  }();
  return patterns;
}

/// A core reason in the window's language: the pattern it was made from, translated, with its
/// values filled in (ReasonPattern::Value: a nested reason said the same way, typed text as
/// typed, numbers tidied); the reason as it is, and `*matched` false, when no pattern made it.
QString saidFromPattern(const QString& reason, bool* matched = nullptr) {
  if (matched) *matched = false;
  for (const ReasonPattern& p : reasonPatterns()) {
    const QRegularExpressionMatch m = p.whole.match(reason);
    if (!m.hasMatch()) continue;
    if (matched) *matched = true;
    std::vector<QString> values(10);
    for (std::size_t g = 0; g < p.value_of_group.size(); ++g) {
      const QString v = m.captured(static_cast<int>(g) + 1);
      QString& said = values[static_cast<std::size_t>(p.value_of_group[g])];
      switch (p.kind_of_group[g]) {
        case ReasonPattern::Value::kReason: said = saidFromPattern(v); break;
        case ReasonPattern::Value::kTyped: said = v; break;
        case ReasonPattern::Value::kOther: said = tidyNumbers(v); break;
      }
    }
    const QString said = coreWord(p.source);
    QString out;
    for (qsizetype i = 0; i < said.size(); ++i) {
      // %1 … %9 (a translation may reorder them), in one pass: a value's own '%' stays.
      if (said[i] == '%' && i + 1 < said.size() && said[i + 1] >= '1' && said[i + 1] <= '9') {
        out += values[static_cast<std::size_t>(said[i + 1].unicode() - '0')];
        ++i;
      } else {
        out += said[i];
      }
    }
    return out;
  }
  return reason;
}

/// "2e+07 is outside [0, 10000000] Pa (why)" → "must be ≤ 1e7 Pa (got 2e7 Pa; why)";
/// empty when the reason is not a range's. `field_unit`: the unit when the range has none.
QString rangeInWords(const QString& reason, const QString& field_unit) {
  static const QRegularExpression range(
      R"(^(\S+)(?: [^\s\[]+)? is outside \[([^,\]]+), ([^\]]+)\] ?([^\s(]*) ?(?:\((.*)\))?$)");
  const QRegularExpressionMatch m = range.match(reason);
  if (!m.hasMatch()) return {};
  bool value_ok = false, lo_ok = false, hi_ok = false;
  const double v = m.captured(1).toDouble(&value_ok);
  const double lo = m.captured(2).toDouble(&lo_ok);
  const double hi = m.captured(3).toDouble(&hi_ok);
  if (!lo_ok || !hi_ok) return {};
  const QString named = m.captured(4).isEmpty() ? field_unit : m.captured(4);
  const QString unit = named.isEmpty() ? QString() : " " + named;
  QString must;
  if (value_ok && v > hi) {
    must = FieldWords::tr("must be ≤ %1").arg(compact(hi) + unit);
  } else if (value_ok && v < lo) {
    must = FieldWords::tr("must be ≥ %1").arg(compact(lo) + unit);
  } else {
    must = FieldWords::tr("must lie in %1 … %2").arg(compact(lo), compact(hi) + unit);
  }
  const QString got = (value_ok ? compact(v) : m.captured(1)) + unit;
  // The range's why: the core's text of the range (its translation when it has one).
  const QString said = m.captured(5).isEmpty()
                           ? FieldWords::tr("got %1").arg(got)
                           : FieldWords::tr("got %1; %2").arg(got, coreWord(m.captured(5).toUtf8().constData()));
  return must + " (" + said + ")";
}

}  // namespace

QString refusalInWords(const std::string& refusal, const Phantom* phantom) {
  const std::size_t colon = refusal.find(": ");
  if (colon == std::string::npos) return QString::fromStdString(refusal);
  const Path path = parsePath(refusal.substr(0, colon));
  const QString head = headOf(path, phantom);
  if (head.isEmpty()) return QString::fromStdString(refusal);
  QString reason = QString::fromStdString(refusal.substr(colon + 2));

  // The subject is named first: the layer's and the target's names inside the reason go.
  if (path.of == Path::Of::kLayer) {
    static const QRegularExpression named(R"( \(layer '[^']*'\)$)");
    reason.remove(named);
  } else if (path.of == Path::Of::kTarget) {
    static const QRegularExpression named(R"(^target -?\d+ (?:at )?)");
    reason.remove(named);
  }
  if (const QString r = rangeInWords(reason, findLabel(path.generic)->unit()); !r.isEmpty()) {
    return head + " " + r;
  }
  // A sentence about the field follows its name ("μ must be ...", "x 120 mm lies outside
  // ..."); anything else is said after a colon. Judged on the core's English.
  static const QRegularExpression sentence(R"(^(?:must |needs |overlaps |at most |-?\d))");
  const bool about_the_field = sentence.match(reason).hasMatch();
  bool matched = false;
  const QString said = saidFromPattern(reason, &matched);
  const bool english = said == reason;
  // A pattern's values are tidied as they are filled in (typed text is kept as typed).
  reason = matched ? keysToLabels(said, path) : tidyNumbers(keysToLabels(said, path));
  reason.replace(">=", "≥").replace("<=", "≤");
  if (english && reason.startsWith("at most ")) reason = "must be " + reason;
  return head + (about_the_field ? " " : ": ") + reason;
}

QString reasonInWords(const std::string& reason) {
  const QString english = QString::fromStdString(reason);
  bool matched = false;
  QString said = saidFromPattern(english, &matched);
  if (!matched || said == english) return english;
  return said.replace(">=", "≥").replace("<=", "≤");
}

QString controllerNameProblem(const std::string& name) {
  ControllerSettings settings;
  try {
    settings = controllerByName(name);
  } catch (const std::invalid_argument& e) {
    return reasonInWords(e.what());
  }
  if (const std::optional<SettingsProblem> p = checkControllerSettings(settings)) {
    return QString::fromStdString(name) + ": " + refusalInWords("controller." + p->key + ": " + p->what);
  }
  return {};
}

QString editableNumber(double v, int precision) {
  QLocale shown;
  shown.setNumberOptions(QLocale::OmitGroupSeparator);
  return shown.toString(v, 'g', precision);
}

std::optional<double> typedNumber(const QString& text) {
  const QString t = text.trimmed();
  QLocale typed;
  typed.setNumberOptions(QLocale::RejectGroupSeparator);
  bool ok = false;
  const double v = typed.toDouble(t, &ok);
  if (ok) return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
  return parseDecimal(t.toStdString());
}

QString notANumberInWords(const std::string& path, const QString& typed, const Phantom* phantom) {
  const Path p = parsePath(path);
  QString head = headOf(p, phantom);
  if (head.isEmpty()) head = QString::fromStdString(path);
  return head + " " + FieldWords::tr("must be a number (got '%1')").arg(typed);
}

}  // namespace needlelab::ui
