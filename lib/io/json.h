// JSON parsing with a nesting limit, for every JSON file the tools read
// (GeoJSON, configurations, presets, groups, cameras, strokes, glTF).
//
// nlohmann's parser itself is iterative, but copying, printing and walking a
// document recurse once per level: a file of 10^5 nested arrays would
// overflow the stack there. Every document is therefore refused above
// max_json_depth levels of arrays and objects, with InputError naming the
// file, before any of it is used.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace gf::io {

constexpr int max_json_depth = 256;

// Parses `text`; InputError naming `where` for invalid JSON (with nlohmann's
// explanation and byte offset) or nesting deeper than max_json_depth.
nlohmann::json parse_json(std::string_view text, const std::string& where);

// Checks the nesting of `text` without building a document (a SAX pass);
// InputError as parse_json. For JSON handed to another parser (glTF).
void check_json_depth(std::string_view text, const std::string& where);

}  // namespace gf::io
