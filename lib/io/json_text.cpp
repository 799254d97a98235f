#include "io/json_text.h"

#include <array>
#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

namespace gf::io {

void append_json_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  // nlohmann's serializer formats doubles with this function (Grisu2, then
  // ".0" for whole numbers); calling it keeps the bytes dump() would write.
  std::array<char, 64> buf;
  char* end = nlohmann::detail::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), end);
}

void append_json_integer(std::string& out, std::int64_t v) {
  std::array<char, 24> buf;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

void append_json_string(std::string& out, std::string_view s) {
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x80 || c == '"' || c == '\\') {
      // Escapes and UTF-8: as nlohmann writes them, checks included.
      out += nlohmann::json(std::string(s)).dump();
      return;
    }
  }
  out += '"';
  out.append(s);
  out += '"';
}

void JsonObjectText::key(std::string_view name) {
  if (!first_) out_ += ',';
  first_ = false;
  out_ += '"';
  out_.append(name);
  out_ += "\":";
}

}  // namespace gf::io
