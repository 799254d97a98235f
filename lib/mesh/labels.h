// Element labels (mesh/model.h Element::label) from a CSV file, as the
// *.labels.csv files next to the project's models: a header line naming the
// columns, one row per element.
//
// Columns: `group` holds the element name (OBJ o/g name, glTF node name);
// the label comes from `label`, or from `ifc_class` when there is no `label`
// column (IFC exports). Other columns are ignored. Fields are separated by
// commas; a field may be double-quoted ("a, b", "" for a quote inside); a
// quoted field does not span lines. Blank lines, a UTF-8 byte order mark and
// CRLF line ends are accepted. Names are compared exactly.
//
// An element takes the label of the row that names it; one without such a
// row whose name is "<name>#K" (a part split off by ElementMode::components,
// mesh/read.h) takes the row of "<name>". Elements no row names keep their
// label (a glTF extras.label, or none): the CSV wins where it says something.
//
// Errors (InputError, where "FILE:N" for line N): an empty file, a header
// without a `group` column or without a `label`/`ifc_class` column, a line
// with another number of fields than the header, an unterminated quote or
// text after a closing quote, a name on two rows, and a CSV that names no
// element of the model (where: FILE).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "mesh/model.h"

namespace gf::mesh {

// Returns how many elements were labelled.
std::size_t apply_labels_csv(Model& model, const std::string& csv_path);

// The same on CSV text; `where` names it in errors.
std::size_t apply_labels(Model& model, std::string_view csv_text, const std::string& where);

}  // namespace gf::mesh
