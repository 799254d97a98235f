// The GIS flags of the forestry tools (ppm-place, grow-trees,
// coverage-infer), declared here once: the CRS of the inputs, the work frame
// and the output CRS (io/geojson.h CrsOptions), the vector format of the
// outputs and the layer of a multi-layer input (io/vector.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "io/geojson.h"
#include "io/vector.h"

namespace gf::io {

struct GisFlags {
  CrsOptions crs;
  std::string format;  // outputs; empty: by extension
  std::string layer;   // the main input's layer
};

// Which of the output flags a tool takes.
struct GisOutputs {
  bool crs = false;     // --output-crs (the tool writes every coordinate it outputs)
  bool format = false;  // --format (the tool writes vector files)
};

// --crs, --work-crs, the output flags asked for, and (when `layer_help` is
// not empty) --layer. CRS values are checked when parsed.
void add_gis_flags(CLI::App& app, GisFlags& flags, const std::string& group, GisOutputs outputs,
                   const std::string& layer_help);

}  // namespace gf::io
