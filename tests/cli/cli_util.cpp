#include "cli_util.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace cli {

using gf::geo::Vec2;

std::string ppm_place_binary() { return std::string(GF_BIN_DIR) + "/ppm-place"; }
std::string fixture(const std::string& name) { return std::string(GF_TEST_DATA) + "/ppm/" + name; }
std::string shared_data(const std::string& rel) {
  const char* env = std::getenv("GF_SHARED_DATA");  // at run time first, then the build's
  return std::string(env && *env ? env : GF_SHARED_DATA) + "/" + rel;
}
std::string config_dir() { return GF_CONFIG_DIR; }

TempDir::TempDir() {
  std::string templ = (fs::temp_directory_path() / "gf-cli-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  path_ = templ;
}

TempDir::~TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const bool failed = info && info->result() && info->result()->Failed();
  if (failed && std::getenv("GF_KEEP_TEMP")) {
    std::fprintf(stderr, "kept %s\n", path_.c_str());
    return;
  }
  // Only the folder mkdtemp made for us (a guard against ever removing
  // anything else, whatever happened to path_).
  const std::string prefix = (fs::temp_directory_path() / "gf-cli-").string();
  const std::string p = path_.string();
  if (p.size() != prefix.size() + 6 || p.compare(0, prefix.size(), prefix) != 0) {
    std::fprintf(stderr, "TempDir: not removing %s: not a folder of ours\n", p.c_str());
    return;
  }
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::vector<std::string> TempDir::entries() const {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(path_)) out.push_back(fs::relative(e.path(), path_).string());
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

}  // namespace

RunResult run_ppm_place(const std::vector<std::string>& args, const TempDir& scratch) {
  return run_tool("ppm-place", args, scratch);
}

namespace {

// Runs `cmd` followed by the quoted `args`.
RunResult run_command(std::string cmd, const std::vector<std::string>& args, const TempDir& scratch) {
  // stdout/stderr captures live next to (not inside) the scratch folder so
  // that "nothing was written to the output folder" can be checked.
  static int counter = 0;
  const std::string base = scratch.path().string() + ".run" + std::to_string(++counter);
  const std::string out = base + ".out", err = base + ".err";
  for (const std::string& a : args) cmd.append(" ").append(shell_quote(a));
  RunResult r;
  r.command = cmd;
  cmd += " >" + shell_quote(out) + " 2>" + shell_quote(err) + " </dev/null";
  const int status = std::system(cmd.c_str());
  r.code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

}  // namespace

RunResult run_tool(const std::string& tool, const std::vector<std::string>& args, const TempDir& scratch) {
  return run_command(
      "GF_CONFIG_DIR=" + shell_quote(config_dir()) + " " + shell_quote(std::string(GF_BIN_DIR) + "/" + tool), args,
      scratch);
}

RunResult run_program(const std::string& program, const std::vector<std::string>& args, const TempDir& scratch) {
  return run_command(shell_quote(program), args, scratch);
}

namespace {
std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  if (at + 4 <= s.size()) std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::string validator_node_path() {
  if (const char* d = std::getenv("GF_GLTF_VALIDATOR_DIR")) return std::string("NODE_PATH=") + shell_quote(d) + " ";
  if (const char* d = std::getenv("NODE_PATH")) return std::string("NODE_PATH=") + shell_quote(d) + " ";
  return "";
}
}  // namespace

std::vector<std::string> files_under(const fs::path& dir, const std::string& skip) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      const std::string rel = fs::relative(e.path(), dir).string();
      if (skip.empty() || rel.rfind(skip, 0) != 0) out.push_back(rel);
    }
  std::sort(out.begin(), out.end());
  return out;
}

Json glb_json(const std::string& bytes) {
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF" || u32(bytes, 4) != 2 || u32(bytes, 8) != bytes.size() ||
      u32(bytes, 16) != 0x4E4F534Au)
    return nullptr;
  return Json::parse(bytes.substr(20, u32(bytes, 12)), nullptr, false);
}

std::string gltf_validator_missing() {
  if (std::system("command -v node >/dev/null 2>&1") != 0) return "Node.js (node) not installed";
  if (std::system((validator_node_path() + "node -e \"require('gltf-validator')\" >/dev/null 2>&1").c_str()) != 0)
    return "gltf-validator not installed (npm install --prefix DIR gltf-validator; "
           "GF_GLTF_VALIDATOR_DIR=DIR/node_modules)";
  return "";
}

std::string gltf_validator_errors(const std::vector<std::string>& files, const TempDir& scratch) {
  const std::string script = scratch.path().string() + ".validate.js";
  write_text(
      script,
      "const v = require('gltf-validator'); const fs = require('fs'); let bad = 0;\n"
      "(async () => { for (const f of process.argv.slice(2)) {\n"
      "  const r = await v.validateBytes(new Uint8Array(fs.readFileSync(f)));\n"
      "  for (const m of r.issues.messages) if (m.severity === 0) console.log(f, m.code, m.pointer, m.message);\n"
      "  if (r.issues.numErrors > 0) bad = 1; }\n"
      "  process.exit(bad); })().catch(e => { console.log(String(e)); process.exit(2); });\n");
  std::string cmd = validator_node_path() + "node " + shell_quote(script);
  for (const std::string& f : files) cmd += " " + shell_quote(f);
  cmd += " > " + shell_quote(script + ".out") + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::string out = read_text(script + ".out");
  std::remove(script.c_str());
  std::remove((script + ".out").c_str());
  if (status != 0 && out.empty()) out = "the validator exited with status " + std::to_string(status);
  return status == 0 ? "" : out;
}

void obj_box(std::ostringstream& out, int& base, const std::string& name, double x, double y, double z, double sx,
             double sy, double sz) {
  // Outward quads, vertex k at (x, y, z) + size * (k&1, k>>1&1, k>>2&1).
  constexpr int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  out << "g " << name << "\n";
  for (int k = 0; k < 8; ++k)
    out << "v " << x + sx * (k & 1) << " " << y + sy * (k >> 1 & 1) << " " << z + sz * (k >> 2 & 1) << "\n";
  for (const auto& q : quads)
    out << "f " << base + q[0] << " " << base + q[1] << " " << base + q[2] << " " << base + q[3] << "\n";
  base += 8;
}

std::string facade_obj() {
  std::ostringstream out;
  int base = 1;
  obj_box(out, base, "wall", 0, 0, 0, 12, 0.3, 10);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c)
      obj_box(out, base, "window_" + std::to_string(r) + "_" + std::to_string(c), 1.0 + 2.2 * c, -0.05, 1.0 + 2.3 * r,
              1.0, 0.1, 1.2);
  return out.str();
}

std::string facade_obj_y_up() {
  std::ostringstream out;
  int base = 1;
  // A box [x, x+sx] x [y, y+sy] x [z, z+sz] turned is the box
  // [x, x+sx] x [z, z+sz] x [-(y+sy), -y].
  const auto box = [&](const std::string& name, double x, double y, double z, double sx, double sy, double sz) {
    obj_box(out, base, name, x, z, -(y + sy), sx, sz, sy);
  };
  box("wall", 0, 0, 0, 12, 0.3, 10);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c)
      box("window_" + std::to_string(r) + "_" + std::to_string(c), 1.0 + 2.2 * c, -0.05, 1.0 + 2.3 * r, 1.0, 0.1, 1.2);
  return out.str();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

Json read_json(const std::string& path) { return Json::parse(read_text(path)); }

std::string without_generator_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    std::size_t k = line.find_first_not_of(" \t");
    if (k != std::string::npos && line.compare(k, 11, "\"generator\"") == 0) continue;
    out += line + "\n";
  }
  return out;
}

std::vector<Plant> load_plants(const std::string& path) {
  const Json doc = read_json(path);
  std::vector<Plant> out;
  for (const Json& f : doc.at("features")) {
    const Json& g = f.at("geometry");
    if (g.at("type") != "Point") throw std::runtime_error("plant geometry is not a Point");
    const Json& pr = f.at("properties");
    Plant p;
    p.id = pr.at("id");
    p.lot_id = pr.at("lot_id");
    p.strategy = pr.at("strategy");
    p.species = pr.at("species");
    p.kind = pr.at("kind");
    p.layer = pr.at("layer");
    p.p = {g.at("coordinates").at(0).get<double>(), g.at("coordinates").at(1).get<double>()};
    p.radius = pr.at("radius");
    p.crown_radius = pr.at("crown_radius");
    p.height = pr.at("height");
    p.age = pr.at("age");
    p.pruning = pr.at("pruning");
    out.push_back(p);
  }
  return out;
}

std::map<std::string, std::vector<Plant>> by_lot(const std::vector<Plant>& plants) {
  std::map<std::string, std::vector<Plant>> m;
  for (const Plant& p : plants) m[p.lot_id].push_back(p);
  return m;
}

namespace {

gf::geo::Ring ring_of(const Json& coords) {
  gf::geo::Ring r;
  for (const Json& c : coords) r.push_back({c.at(0).get<double>(), c.at(1).get<double>()});
  if (r.size() > 1 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
  return r;
}

gf::geo::Polygon polygon_of(const Json& rings) {
  gf::geo::Polygon p;
  for (std::size_t k = 0; k < rings.size(); ++k) {
    if (k == 0)
      p.outer = ring_of(rings[k]);
    else
      p.holes.push_back(ring_of(rings[k]));
  }
  return p;
}

std::vector<Vec2> positions(const Json& v) {
  std::vector<Vec2> out;
  if (v.is_array())
    for (const Json& c : v) out.push_back({c.at(0).get<double>(), c.at(1).get<double>()});
  return out;
}

}  // namespace

gf::geo::MultiPolygon geometry_polygons(const Json& g) {
  gf::geo::MultiPolygon m;
  if (g.at("type") == "Polygon")
    m.push_back(polygon_of(g.at("coordinates")));
  else if (g.at("type") == "MultiPolygon")
    for (const Json& p : g.at("coordinates")) m.push_back(polygon_of(p));
  return m;
}

const InLot* Input::lot(const std::string& id) const {
  for (const InLot& l : lots)
    if (l.id == id) return &l;
  return nullptr;
}

Input load_input(const std::string& path) {
  const Json doc = read_json(path);
  Input in;
  for (const Json& f : doc.at("features")) {
    const Json props = f.value("properties", Json::object());
    const std::string kind = props.value("kind", std::string("lot"));
    if (kind == "road") continue;
    if (kind == "building") {
      InBuilding b;
      b.id = props.value("id", std::string());
      b.footprint = geometry_polygons(f.at("geometry"));
      if (props.contains("doors")) b.doors = positions(props["doors"]);
      if (props.contains("windows")) b.windows = positions(props["windows"]);
      in.buildings.push_back(std::move(b));
    } else {
      InLot l;
      if (f.contains("id"))
        l.id = f["id"].is_string() ? f["id"].get<std::string>() : f["id"].dump();
      else if (props.contains("id"))
        l.id = props["id"].is_string() ? props["id"].get<std::string>() : props["id"].dump();
      l.zone = props.value("zone", std::string());
      l.shape = geometry_polygons(f.at("geometry"));
      l.properties = props;
      in.lots.push_back(std::move(l));
    }
  }
  return in;
}

Clearances zone_clearances(const std::string& zone) {
  const Json z = read_json(config_dir() + "/zones.json");
  Clearances c;
  auto apply = [&](const Json& e) {
    if (!e.is_object()) return;
    c.walls = e.value("walls", c.walls);
    c.doors = e.value("doors", c.doors);
    c.windows = e.value("windows", c.windows);
  };
  if (z.contains("defaults")) apply(z["defaults"].value("envelope", Json()));
  if (z.contains("zones") && z["zones"].contains(zone)) apply(z["zones"][zone].value("envelope", Json()));
  return c;
}

namespace {

std::string fmt(Vec2 p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

}  // namespace

std::string check_inside_lots(const std::vector<Plant>& plants, const Input& input) {
  for (const Plant& p : plants) {
    const InLot* lot = input.lot(p.lot_id);
    if (!lot) return "plant " + p.id + " names unknown lot '" + p.lot_id + "'";
    if (!gf::geo::contains(lot->shape, p.p) && gf::geo::distance_to_boundary(lot->shape, p.p) > kTol)
      return "plant " + p.id + " at " + fmt(p.p) + " lies outside its lot (or in a hole), " +
             std::to_string(gf::geo::distance_to_boundary(lot->shape, p.p)) + " m from the lot edge";
  }
  return "";
}

std::string check_building_envelopes(const std::vector<Plant>& plants, const Input& input) {
  for (const Plant& p : plants) {
    const InLot* lot = input.lot(p.lot_id);
    const Clearances c = zone_clearances(lot ? lot->zone : "other");
    for (const InBuilding& b : input.buildings) {
      if (gf::geo::contains(b.footprint, p.p))
        return "plant " + p.id + " at " + fmt(p.p) + " stands inside building " + b.id;
      const double dw = gf::geo::distance_to_boundary(b.footprint, p.p);
      if (dw < c.walls - kTol)
        return "plant " + p.id + " at " + fmt(p.p) + " is " + std::to_string(dw) + " m from a wall of building " +
               b.id + " (clearance " + std::to_string(c.walls) + ")";
      for (Vec2 d : b.doors)
        if (gf::geo::distance(p.p, d) < c.doors - kTol)
          return "plant " + p.id + " at " + fmt(p.p) + " is " + std::to_string(gf::geo::distance(p.p, d)) +
                 " m from door " + fmt(d) + " of building " + b.id + " (clearance " + std::to_string(c.doors) + ")";
      for (Vec2 w : b.windows)
        if (gf::geo::distance(p.p, w) < c.windows - kTol)
          return "plant " + p.id + " at " + fmt(p.p) + " is " + std::to_string(gf::geo::distance(p.p, w)) +
                 " m from window " + fmt(w) + " of building " + b.id + " (clearance " + std::to_string(c.windows) + ")";
    }
  }
  return "";
}

std::string check_spacing(const std::vector<Plant>& plants, double tol) {
  for (const auto& [lot, ps] : by_lot(plants))
    for (std::size_t i = 0; i < ps.size(); ++i)
      for (std::size_t j = i + 1; j < ps.size(); ++j) {
        const double d = gf::geo::distance(ps[i].p, ps[j].p);
        if (d < ps[i].radius + ps[j].radius - tol) {
          std::ostringstream s;
          s << "plants " << ps[i].id << " (r " << ps[i].radius << ", layer " << ps[i].layer << ") and " << ps[j].id
            << " (r " << ps[j].radius << ", layer " << ps[j].layer << ") are " << d << " m apart, less than "
            << ps[i].radius + ps[j].radius;
          return s.str();
        }
      }
  return "";
}

namespace {

struct Disc {
  Vec2 c;
  double r;
};
Disc from2(Vec2 a, Vec2 b) { return {{(a.x + b.x) / 2, (a.y + b.y) / 2}, gf::geo::distance(a, b) / 2}; }
Disc from3(Vec2 a, Vec2 b, Vec2 c) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2 * (bx * cy - by * cx);
  if (std::abs(d) < 1e-12) {
    Disc best = from2(a, b);
    for (Disc o : {from2(a, c), from2(b, c)})
      if (o.r > best.r) best = o;
    return best;
  }
  const double ux = (cy * (bx * bx + by * by) - by * (cx * cx + cy * cy)) / d;
  const double uy = (bx * (cx * cx + cy * cy) - cx * (bx * bx + by * by)) / d;
  const Vec2 centre{a.x + ux, a.y + uy};
  return {centre, gf::geo::distance(centre, a)};
}
bool in(const Disc& d, Vec2 p) { return gf::geo::distance(d.c, p) <= d.r * (1 + 1e-12) + 1e-9; }

}  // namespace

double enclosing_radius(const std::vector<Vec2>& input) {
  if (input.empty()) return 0.0;
  std::vector<Vec2> pts = input;
  std::mt19937 g(7);
  std::shuffle(pts.begin(), pts.end(), g);
  Disc d{pts[0], 0.0};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (in(d, pts[i])) continue;
    d = {pts[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (in(d, pts[j])) continue;
      d = from2(pts[i], pts[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!in(d, pts[k])) d = from3(pts[i], pts[j], pts[k]);
    }
  }
  return d.r;
}

int components(const std::vector<Vec2>& pts, double link) {
  std::vector<int> parent(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j)
      if (gf::geo::distance(pts[i], pts[j]) <= link) parent[find(static_cast<int>(i))] = find(static_cast<int>(j));
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) n += find(static_cast<int>(i)) == static_cast<int>(i);
  return n;
}

std::vector<double> nearest_neighbour(const std::vector<Vec2>& pts) {
  std::vector<double> out(pts.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      if (i != j) out[i] = std::min(out[i], gf::geo::distance(pts[i], pts[j]));
  return out;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

Json lot_feature(const std::string& id, const std::string& zone, const std::vector<std::vector<double>>& ring,
                 const Json& strategy, const Json& ppm) {
  Json coords = Json::array();
  for (const auto& c : ring) coords.push_back({c.at(0), c.at(1)});
  coords.push_back({ring.front().at(0), ring.front().at(1)});
  Json props = {{"id", id}, {"zone", zone}};
  if (!strategy.is_null()) props["strategy"] = strategy;
  if (!ppm.is_null()) props["ppm"] = ppm;
  return {{"type", "Feature"},
          {"properties", props},
          {"geometry", {{"type", "Polygon"}, {"coordinates", Json::array({coords})}}}};
}

Json copies_of_lot(const std::string& prefix, int copies, const std::string& zone,
                   const std::vector<std::vector<double>>& ring, const Json& strategy, const Json& ppm, double shift) {
  std::vector<Json> features;
  for (int k = 0; k < copies; ++k) {
    std::vector<std::vector<double>> moved = ring;
    for (auto& c : moved) c[0] += shift * k;
    features.push_back(lot_feature(prefix + "-" + std::to_string(k), zone, moved, strategy, ppm));
  }
  return feature_collection(features);
}

Json feature_collection(const std::vector<Json>& features) {
  return {{"type", "FeatureCollection"}, {"features", features}};
}

}  // namespace cli
