// JSON text written straight into a string, for outputs too large to build
// as a document first (ppm-place's plants: a nlohmann document costs about
// 1 kB and a dozen allocations a plant; this costs the bytes).
//
// The bytes are exactly those nlohmann::json::dump() prints for the same
// values: numbers through nlohmann's own shortest round-trip formatter
// ("1.0" for a whole double, "null" for NaN and infinities), strings with
// its escapes (and its check of the UTF-8, which throws on a bad byte). Keys
// are written in the order given; dump() sorts them, so callers give them
// sorted to match.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace gf::io {

void append_json_number(std::string& out, double v);
void append_json_integer(std::string& out, std::int64_t v);
void append_json_string(std::string& out, std::string_view s);

// A JSON object written member by member, the separators kept for the caller:
//   JsonObjectText o(out);
//   o.key("age"); append_json_number(out, 3.5);
//   o.key("id");  append_json_string(out, id);
//   o.close();
class JsonObjectText {
 public:
  explicit JsonObjectText(std::string& out) : out_(out) { out_ += '{'; }
  // Writes the separator and "name": (the name is taken as it is: plain
  // ASCII without quotes or backslashes).
  void key(std::string_view name);
  void close() { out_ += '}'; }

 private:
  std::string& out_;
  bool first_ = true;
};

}  // namespace gf::io
