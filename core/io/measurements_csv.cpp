#include "io/measurements_csv.h"

#include <cmath>
#include <map>
#include <iomanip>
#include <sstream>

#include "io/atomic_file.h"
#include "io/numbers.h"

namespace needlelab {

namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    // Trim blanks and a trailing carriage return.
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

std::string normalizedCsvText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // the UTF-8 BOM spreadsheets write
  for (; i < text.size(); ++i) {
    if (text[i] == '\r') {
      out += '\n';
      if (i + 1 < text.size() && text[i + 1] == '\n') ++i;  // CRLF
    } else {
      out += text[i];
    }
  }
  return out;
}

MeasurementSet parseMeasurements(const std::string& text, const std::string& source,
                                 const Scene& scene) {
  MeasurementSet set;
  set.source = source;
  std::stringstream in(normalizedCsvText(text));
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) -> void {
    throw MeasurementError(source + ":" + std::to_string(line_no) + ": " + what);
  };
  // Header: the column names.
  std::map<std::string, int> col;
  std::size_t n_cols = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const std::size_t first = line.find_first_not_of(" \t\r");
        first == std::string::npos || line[first] == '#') {
      continue;  // blank, or a comment (indented ones too)
    }
    const std::vector<std::string> names = splitCsvLine(line);
    n_cols = names.size();
    for (std::size_t i = 0; i < names.size(); ++i) {
      static const char* kKnown[] = {"depth_mm", "x_mm", "y_mm", "slope", "insertion", "y_entry_mm"};
      bool known = false;
      for (const char* k : kKnown) known = known || names[i] == k;
      if (!known) {
        fail("unknown column '" + names[i] +
             "' (columns: depth_mm, y_mm, and optionally x_mm, slope, insertion, y_entry_mm)");
      }
      if (col.count(names[i])) fail("column '" + names[i] + "' appears twice");
      col[names[i]] = static_cast<int>(i);
    }
    break;
  }
  if (col.empty()) fail("no header line (expected e.g. depth_mm,y_mm)");
  for (const char* required : {"depth_mm", "y_mm"}) {
    if (!col.count(required)) fail(std::string("missing column '") + required + "'");
  }
  const double tissue_end = scene.tissue.layers.empty() ? 0.0 : scene.tissue.layers.back().x_end_mm;
  const double length = scene.needle.length_mm;

  // Rows.
  while (std::getline(in, line)) {
    ++line_no;
    if (const std::size_t first = line.find_first_not_of(" \t\r");
        first == std::string::npos || line[first] == '#') {
      continue;  // blank, or a comment (indented ones too)
    }
    const std::vector<std::string> cells = splitCsvLine(line);
    if (cells.size() != n_cols) {
      fail("expected " + std::to_string(n_cols) + " fields, found " + std::to_string(cells.size()));
    }
    auto number = [&](const char* name) {
      const std::string& s = cells[col.at(name)];
      const std::optional<double> v = parseDecimal(s);
      if (!v) fail(std::string("column '") + name + "': '" + s + "' is not a finite decimal number");
      return *v;
    };
    Measurement m;
    m.line = line_no;
    m.depth_mm = number("depth_mm");
    m.y_mm = number("y_mm");
    if (col.count("x_mm") && !cells[col.at("x_mm")].empty()) {
      m.has_x = true;
      m.x_mm = number("x_mm");
    }
    if (col.count("slope") && !cells[col.at("slope")].empty()) {
      m.has_slope = true;
      m.slope = number("slope");
    }
    if (col.count("insertion")) {
      const double id = number("insertion");
      if (id != std::floor(id) || id < 0.0 || id > 1e6) {
        fail("column 'insertion': must be an integer from 0 to 1000000");
      }
      m.insertion = static_cast<int>(id);
    }
    if (col.count("y_entry_mm")) m.y_entry_mm = number("y_entry_mm");
    // Physically possible values only (a lateral position of 1e308 mm would make the fit's
    // residual infinite): phantoms/measurements/README.md, "Ranges".
    if (std::abs(m.y_mm) > kMaxLateralMm) {
      fail("y_mm " + std::to_string(m.y_mm) + " is outside [-" + std::to_string(int(kMaxLateralMm)) + ", " +
           std::to_string(int(kMaxLateralMm)) + "] mm");
    }
    if (std::abs(m.y_entry_mm) > kMaxLateralMm) {
      fail("y_entry_mm " + std::to_string(m.y_entry_mm) + " is outside [-" + std::to_string(int(kMaxLateralMm)) +
           ", " + std::to_string(int(kMaxLateralMm)) + "] mm");
    }
    if (m.has_slope && std::abs(m.slope) > kMaxSlope) {
      fail("slope " + std::to_string(m.slope) + " is outside [-1, 1] (dy/dx, not percent)");
    }
    if (m.depth_mm <= 0.0 || m.depth_mm > tissue_end) {
      fail("depth " + std::to_string(m.depth_mm) + " mm is outside the phantom's tissue (0 to " +
           std::to_string(tissue_end) + " mm)");
    }
    if (m.has_x && (m.x_mm > m.depth_mm || m.x_mm < m.depth_mm - length)) {
      fail("x " + std::to_string(m.x_mm) + " mm is not on the needle inserted to " +
           std::to_string(m.depth_mm) + " mm");
    }
    set.points.push_back(m);
  }
  if (set.points.empty()) fail("no measurements");
  return set;
}

MeasurementSet loadMeasurements(const std::filesystem::path& file, const Scene& scene) {
  const std::string text = readFileOr<MeasurementError>(file, kMaxCsvBytes);
  return parseMeasurements(text, file.string(), scene);
}

std::string measurementsToCsv(const MeasurementSet& set) {
  std::ostringstream s;
  s << std::setprecision(17);
  s << "insertion,y_entry_mm,depth_mm,x_mm,y_mm,slope\n";
  for (const Measurement& m : set.points) {
    s << m.insertion << ',' << m.y_entry_mm << ',' << m.depth_mm << ',';
    if (m.has_x) s << m.x_mm;
    s << ',' << m.y_mm << ',';
    if (m.has_slope) s << m.slope;
    s << '\n';
  }
  return s.str();
}

}  // namespace needlelab
