#include "io/gis_flags.h"

#include "core/error.h"
#include "geo/crs.h"

namespace gf::io {

namespace {

// A CRS flag's value must be one PROJ reads; the message names the flag.
CLI::Validator crs_validator(const std::string& flag) {
  return CLI::Validator(
      [flag](std::string& value) -> std::string {
        try {
          (void)geo::Crs::parse(value, flag);
        } catch (const Error& e) {
          return e.what();
        }
        return "";
      },
      "CRS");
}

}  // namespace

void add_gis_flags(CLI::App& app, GisFlags& flags, const std::string& group, GisOutputs outputs,
                   const std::string& layer_help) {
  app.add_option("--crs", flags.crs.crs,
                 "CRS of the inputs (EPSG:n, WKT, PROJJSON, PROJ string) where the files state none; a file stating "
                 "another is an error (default: the files' own, else WGS 84 lon/lat)")
      ->check(crs_validator("--crs"))
      ->group(group);
  app.add_option("--work-crs", flags.crs.work_crs,
                 "Projected CRS in metres to work in (default: the UTM zone of the data's centre)")
      ->check(crs_validator("--work-crs"))
      ->group(group);
  if (outputs.crs)
    app.add_option("--output-crs", flags.crs.output_crs, "CRS of the outputs (default: the inputs')")
        ->check(crs_validator("--output-crs"))
        ->group(group);
  if (outputs.format)
    app.add_option("--format", flags.format,
                   "Format of the vector outputs: " + vector_format_names() +
                       " (default: by extension: .gpkg, .shp, .fgb, .geojsons; else GeoJSON)")
        ->check([](const std::string& v) -> std::string {
          try {
            (void)vector_format("", v);
          } catch (const Error& e) {
            return e.what();
          }
          return "";
        })
        ->group(group);
  if (!layer_help.empty()) app.add_option("--layer", flags.layer, layer_help)->group(group);
}

}  // namespace gf::io
