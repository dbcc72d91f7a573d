#include "io/json_fields.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace needlelab {
namespace {

using json = nlohmann::json;

/// A SAX pass that refuses what the DOM parser would accept silently: a key twice in one
/// object and nesting deeper than the limit. It builds nothing, so the check is linear in the
/// document (nlohmann's callback parser rescans the parent container at every object's end,
/// quadratic for an array of 10⁵ objects).
class StrictChecker final : public nlohmann::json_sax<json> {
 public:
  StrictChecker(const std::string& text, int max_depth) : text_(text), max_depth_(max_depth) {}

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    if (keys_.back().insert(k).second) return true;
    problem_ = "the key \"" + k + "\" appears twice in one object";
    return false;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& e) override {
    if (e.id == 406) {  // out_of_range: a number beyond double's range, e.g. 1e400
      const std::size_t start = position >= last_token.size() ? position - last_token.size() : 0;
      problem_ = JsonFields<std::runtime_error>::where(text_, start) + ": the number " + last_token +
                 " is beyond the range of a double";
    } else if (std::string_view(e.what()).find("UTF-8") != std::string_view::npos) {
      // Text in another encoding (Latin-1 notes, say): the place and the reason, not a syntax
      // error.
      problem_ = JsonFields<std::runtime_error>::where(text_, position == 0 ? 0 : position - 1) +
                 ": not UTF-8 text (a byte that is not part of a UTF-8 character in a string)";
    } else {
      problem_ = "JSON syntax error at " +
                 JsonFields<std::runtime_error>::where(text_, position == 0 ? 0 : position - 1) +
                 " (not valid JSON; NaN and Infinity are not allowed)";
    }
    return false;
  }

  const std::string& problem() const { return problem_; }

 private:
  bool open(bool object) {
    if (static_cast<int>(depth_.size()) >= max_depth_) {
      problem_ = "nested deeper than " + std::to_string(max_depth_) + " levels";
      return false;
    }
    depth_.push_back(object);
    if (object) keys_.emplace_back();
    return true;
  }
  bool close() {
    if (!depth_.empty() && depth_.back()) keys_.pop_back();
    depth_.pop_back();
    return true;
  }

  const std::string& text_;
  int max_depth_;
  std::vector<bool> depth_;                            // open containers, true for objects
  std::vector<std::unordered_set<std::string>> keys_;  // keys seen per open object
  std::string problem_;
};

}  // namespace

std::string checkStrictJson(const std::string& text, int max_depth) {
  // nlohmann's lexer takes a NUL byte for the end of the input: anything after one would be
  // ignored unseen.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    return JsonFields<std::runtime_error>::where(text, nul) +
           ": a NUL byte (not a text file, or content after the document)";
  }
  StrictChecker checker(text, max_depth);
  if (json::sax_parse(text, &checker)) return {};
  return checker.problem().empty() ? std::string("not a JSON document") : checker.problem();
}

}  // namespace needlelab
