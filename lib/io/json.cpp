#include "io/json.h"

#include "core/error.h"

namespace gf::io {

namespace {

using Json = nlohmann::json;

std::string too_deep() { return "JSON nested deeper than " + std::to_string(max_json_depth) + " levels"; }

// nlohmann's message carries its own prefix "[json.exception.parse_error.101] ";
// keep only the explanation, which names the byte offset.
std::string explanation(const std::exception& e) {
  std::string what = e.what();
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

// A SAX consumer that only counts levels and stops at the limit.
struct DepthCounter : nlohmann::json_sax<Json> {
  int depth = 0;
  bool deep = false;
  std::string error;

  bool open() {
    if (++depth > max_json_depth) deep = true;
    return !deep;
  }
  bool close() {
    --depth;
    return true;
  }
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error = explanation(e);
    return false;
  }
};

}  // namespace

Json parse_json(std::string_view text, const std::string& where) {
  // Depth first, without a document (nlohmann's parser callback would do it
  // in one pass, but rescans the enclosing array at each object's end: an
  // array of 200,000 objects took seven times as long).
  check_json_depth(text, where);
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {
    throw InputError(where, "invalid JSON: " + explanation(e));
  }
}

void check_json_depth(std::string_view text, const std::string& where) {
  DepthCounter counter;
  Json::sax_parse(text.begin(), text.end(), &counter);
  if (counter.deep) throw InputError(where, too_deep());
  if (!counter.error.empty()) throw InputError(where, "invalid JSON: " + counter.error);
}

}  // namespace gf::io
