// SPDX-License-Identifier: GPL-3.0-or-later
// Element labels from a CSV file (mesh/labels.h).
#include "mesh/labels.h"

#include <algorithm>
#include <cctype>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/output.h"

namespace gf::mesh {

namespace {

// One line split into fields (RFC 4180 without line breaks inside quotes).
std::vector<std::string> split_fields(std::string_view line, const std::string& where) {
  std::vector<std::string> fields(1);
  std::size_t i = 0;
  bool field_start = true;
  while (i < line.size()) {
    const char c = line[i];
    if (c == ',') {
      fields.emplace_back();
      field_start = true;
      ++i;
    } else if (c == '"' && field_start) {
      ++i;
      for (;;) {
        if (i >= line.size()) throw InputError(where, "unterminated quote");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            fields.back() += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        fields.back() += line[i++];
      }
      if (i < line.size() && line[i] != ',') throw InputError(where, "text after a closing quote");
      field_start = false;
    } else {
      fields.back() += c;
      field_start = false;
      ++i;
    }
  }
  return fields;
}

// "name#K" -> "name" for a part split off by ElementMode::components; else empty.
std::string_view split_base(const std::string& name) {
  const std::size_t h = name.rfind('#');
  if (h == std::string::npos || h == 0 || h + 1 == name.size()) return {};
  if (!std::all_of(name.begin() + static_cast<std::ptrdiff_t>(h) + 1, name.end(),
                   [](unsigned char c) { return std::isdigit(c) != 0; }))
    return {};
  return std::string_view(name).substr(0, h);
}

}  // namespace

std::size_t apply_labels(Model& model, std::string_view text, const std::string& where) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM of spreadsheet exports
  auto at = [&](std::size_t line) { return where + ":" + std::to_string(line); };

  std::vector<std::string> header;
  std::size_t group_col = 0, label_col = 0, columns = 0;
  struct Row {
    std::string label;
    std::size_t line;
  };
  std::unordered_map<std::string, Row> rows;
  std::string first_name;
  std::size_t first_line = 0;

  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    std::vector<std::string> f = split_fields(line, at(line_no));
    if (header.empty()) {
      header = std::move(f);
      columns = header.size();
      auto column = [&](const char* name) {
        for (std::size_t k = 0; k < header.size(); ++k)
          if (header[k] == name) return k;
        return header.size();
      };
      group_col = column("group");
      if (group_col == header.size()) throw InputError(at(line_no), "no 'group' column in the header");
      label_col = column("label");
      if (label_col == header.size()) label_col = column("ifc_class");
      if (label_col == header.size()) throw InputError(at(line_no), "no 'label' or 'ifc_class' column in the header");
      continue;
    }
    if (f.size() != columns)
      throw InputError(at(line_no), std::to_string(f.size()) + " fields, the header has " + std::to_string(columns));
    const auto [it, fresh] = rows.try_emplace(f[group_col], Row{f[label_col], line_no});
    if (!fresh)
      throw InputError(at(line_no), "'" + f[group_col] + "' is also on line " + std::to_string(it->second.line));
    if (first_line == 0) first_name = f[group_col], first_line = line_no;
  }
  if (header.empty())
    throw InputError(at(1), "empty: expected a header with 'group' and 'label' (or 'ifc_class') columns");

  std::size_t labelled = 0;
  for (Element& e : model.elements) {
    auto it = rows.find(e.name);
    if (it == rows.end()) {
      const std::string_view base = split_base(e.name);
      if (!base.empty()) it = rows.find(std::string(base));
    }
    if (it == rows.end()) continue;
    e.label = it->second.label;
    ++labelled;
  }
  if (labelled == 0)
    throw InputError(where, "names none of the model's " + std::to_string(model.elements.size()) + " elements" +
                                (first_line ? " (line " + std::to_string(first_line) + ": '" + first_name + "')"
                                            : std::string(" (no rows)")));
  return labelled;
}

std::size_t apply_labels_csv(Model& model, const std::string& csv_path) {
  return apply_labels(model, read_file(csv_path), csv_path);
}

}  // namespace gf::mesh
