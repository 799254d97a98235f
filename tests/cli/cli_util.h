// Helpers for the end-to-end tests of the command-line tools: run a binary,
// give each test a scratch folder, read GeoJSON outputs back and check
// geometric properties of the placed plants.
#pragma once

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"

namespace cli {

using Json = nlohmann::json;
namespace fs = std::filesystem;

// Paths baked in by tests/CMakeLists.txt.
std::string ppm_place_binary();                   // GF_BIN_DIR/ppm-place
std::string fixture(const std::string& name);     // GF_TEST_DATA/ppm/NAME
std::string shared_data(const std::string& rel);  // $GF_SHARED_DATA/REL at run time, else the build's
std::string config_dir();                         // GF_CONFIG_DIR

struct RunResult {
  int code = -1;    // exit status (-1 when the process did not exit normally)
  std::string out;  // standard output
  std::string err;  // standard error
  std::string command;
};

// A fresh folder under the system temp dir, removed when the test ends
// (kept when the test failed and GF_KEEP_TEMP is set, for debugging).
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Names of every entry (recursively, relative), sorted.
  std::vector<std::string> entries() const;

 private:
  fs::path path_;
};

// Runs ppm-place with `args` (each quoted for the shell) and GF_CONFIG_DIR
// set; stdout and stderr go to files in `scratch` and are read back.
RunResult run_ppm_place(const std::vector<std::string>& args, const TempDir& scratch);
// The same for any tool of the project (GF_BIN_DIR/TOOL).
RunResult run_tool(const std::string& tool, const std::vector<std::string>& args, const TempDir& scratch);
// The same for a program found on PATH (ogr2ogr, ogrinfo).
RunResult run_program(const std::string& program, const std::vector<std::string>& args, const TempDir& scratch);

// OBJ text of a box [x, x+sx] x [y, y+sy] x [z, z+sz] as group `name`, six
// outward quads; `base` is the next 1-based vertex index (advanced by 8).
void obj_box(std::ostringstream& out, int& base, const std::string& name, double x, double y, double z, double sx,
             double sy, double sz);
// A 12 x 10 m wall ("wall") with a 5 x 4 grid of 1 x 1.2 m windows
// ("window_R_C") standing 5 cm proud of it, as OBJ text.
std::string facade_obj();
// The same facade as a y-up file holds it (IFC and AC3D exports): every
// point (x, y, z) written as (x, z, -y), which a y-up reading turns back.
std::string facade_obj_y_up();

// The JSON chunk of a GLB, after checking the header; null on a bad file.
Json glb_json(const std::string& bytes);
// Why the Khronos glTF validator cannot run here ("" when it can): Node.js
// and the npm package gltf-validator, found through GF_GLTF_VALIDATOR_DIR
// (a node_modules folder) or NODE_PATH.
std::string gltf_validator_missing();
// The validator's errors for the files, one line each ("" when none).
std::string gltf_validator_errors(const std::vector<std::string>& files, const TempDir& scratch);

// The regular files under `dir`, relative and sorted, but those under
// `skip` ("shards/": a sharded run's records).
std::vector<std::string> files_under(const fs::path& dir, const std::string& skip = "");

std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);
Json read_json(const std::string& path);
// The file's bytes without the line that starts with "generator" (the
// output puts the generator object, which holds the command line, alone on
// one line).
std::string without_generator_line(const std::string& text);

// One output plant.
struct Plant {
  std::string id, lot_id, strategy, species, kind;
  int layer = -1;
  gf::geo::Vec2 p;
  double radius = 0.0, crown_radius = 0.0, height = 0.0, age = 0.0, pruning = 0.0;
};
std::vector<Plant> load_plants(const std::string& path);
std::map<std::string, std::vector<Plant>> by_lot(const std::vector<Plant>& plants);

// Lots and buildings of a planar (metres) input file, read independently
// of the library's reader.
struct InLot {
  std::string id, zone;
  gf::geo::MultiPolygon shape;
  Json properties;
};
struct InBuilding {
  std::string id;
  gf::geo::MultiPolygon footprint;
  std::vector<gf::geo::Vec2> doors, windows;
};
struct Input {
  std::vector<InLot> lots;
  std::vector<InBuilding> buildings;
  const InLot* lot(const std::string& id) const;
};
Input load_input(const std::string& path);
gf::geo::MultiPolygon geometry_polygons(const Json& geometry);  // Polygon / MultiPolygon, closing vertex dropped

// Building envelope of a zone from configs/zones.json (defaults, then zone).
struct Clearances {
  double walls = 2.0, doors = 6.0, windows = 3.0;
};
Clearances zone_clearances(const std::string& zone);

// Geometry checks; each returns "" or a description of the first violation.
// Tolerances account for the output rounding (3 decimals in metres).
inline constexpr double kTol = 3e-3;
std::string check_inside_lots(const std::vector<Plant>& plants, const Input& input);
std::string check_building_envelopes(const std::vector<Plant>& plants, const Input& input);
std::string check_spacing(const std::vector<Plant>& plants, double tol = kTol);  // all pairs of each lot

// Minimum enclosing circle radius of the points (Welzl, iterative).
double enclosing_radius(const std::vector<gf::geo::Vec2>& pts);
// Number of connected components of the graph "distance <= link".
int components(const std::vector<gf::geo::Vec2>& pts, double link);
// Nearest-neighbour distance of every point (infinity for a lone point).
std::vector<double> nearest_neighbour(const std::vector<gf::geo::Vec2>& pts);
double mean(const std::vector<double>& v);

// Fixture makers for tests that vary parameters: a planar FeatureCollection
// of `copies` copies of `ring` (shifted far apart so that neither context nor
// buildings couple them), ids PREFIX-0, PREFIX-1, ... with the given zone,
// strategy and ppm.
Json lot_feature(const std::string& id, const std::string& zone, const std::vector<std::vector<double>>& ring,
                 const Json& strategy, const Json& ppm);
Json copies_of_lot(const std::string& prefix, int copies, const std::string& zone,
                   const std::vector<std::vector<double>>& ring, const Json& strategy, const Json& ppm,
                   double shift = 1000.0);
Json feature_collection(const std::vector<Json>& features);

}  // namespace cli
