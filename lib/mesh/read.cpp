// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/read.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <unordered_map>

#include "core/error.h"
#include "core/output.h"
#include "mesh/formats.h"

namespace gf::mesh {

namespace detail {

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Next whitespace-separated token; advances `s`.
std::string_view next_token(std::string_view& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) {
    s = {};
    return {};
  }
  const auto e = s.find_first_of(" \t\r", b);
  const auto tok = s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b);
  s = e == std::string_view::npos ? std::string_view{} : s.substr(e);
  return tok;
}

struct ObjBuilder {
  const std::string& where;
  Up up;
  const ReadOptions& limits;
  std::vector<Vec3> vertices;
  Model model;
  std::unordered_map<std::string, std::size_t> by_name;
  std::vector<std::vector<std::uint32_t>> faces;  // global vertex indices per element
  std::vector<bool> has_material;
  std::size_t current = static_cast<std::size_t>(-1);

  std::size_t element(const std::string& name, std::size_t line_no) {
    const auto [it, fresh] = by_name.try_emplace(name, model.elements.size());
    if (fresh) {
      if (model.elements.size() >= limits.max_elements)
        throw InputError(where + ":" + std::to_string(line_no),
                         "more than " + std::to_string(limits.max_elements) + " o/g names (the limit of elements" +
                             (limits.max_elements_flag.empty() ? std::string() : ", " + limits.max_elements_flag) +
                             ")");
      Element e;
      e.name = name;
      model.elements.push_back(std::move(e));
      faces.emplace_back();
      has_material.push_back(false);
    }
    return it->second;
  }
};

}  // namespace

Model parse_obj(std::string_view text, const std::string& where, Up up, const ReadOptions& limits) {
  ObjBuilder b{where, up, limits, {}, {}, {}, {}, {}};
  std::uint64_t triangles = 0;
  std::size_t line_no = 0;
  std::vector<std::uint32_t> poly;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    std::string_view rest = line;
    const std::string_view key = next_token(rest);
    if (key.empty()) continue;
    const auto at = [&] { return where + ":" + std::to_string(line_no); };
    if (key == "v") {
      Vec3 p{};
      for (double& c : p) {
        const std::string_view tok = next_token(rest);
        const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), c);
        if (tok.empty() || r.ec != std::errc() || r.ptr != tok.data() + tok.size())
          throw InputError(at(), "malformed vertex coordinate '" + std::string(tok) + "'");
        if (!std::isfinite(c)) throw InputError(at(), "coordinate is not a finite number (NaN or infinite)");
      }
      if (up == Up::y) p = {p[0], p[2] == 0.0 ? 0.0 : -p[2], p[1]};
      if (b.vertices.size() >= limits.max_vertices)
        throw InputError(at(), "more than " + std::to_string(limits.max_vertices) + " vertices (the limit)");
      b.vertices.push_back(p);
    } else if (key == "f") {
      if (b.current == static_cast<std::size_t>(-1)) b.current = b.element("default", line_no);
      poly.clear();
      for (std::string_view tok = next_token(rest); !tok.empty(); tok = next_token(rest)) {
        const std::string_view vtok = tok.substr(0, tok.find('/'));
        long long idx = 0;
        const auto r = std::from_chars(vtok.data(), vtok.data() + vtok.size(), idx);
        if (vtok.empty() || r.ec != std::errc() || r.ptr != vtok.data() + vtok.size())
          throw InputError(at(), "malformed face index '" + std::string(tok) + "'");
        const long long n = static_cast<long long>(b.vertices.size());
        const long long abs = idx < 0 ? n + idx : idx - 1;
        if (idx == 0 || abs < 0 || abs >= n)
          throw InputError(
              at(), "face index " + std::to_string(idx) + " out of range (" + std::to_string(n) + " vertices so far)");
        poly.push_back(static_cast<std::uint32_t>(abs));
      }
      if (poly.size() < 3) {
        ++b.model.dropped_degenerate;
        continue;
      }
      triangles += poly.size() - 2;
      if (triangles > limits.max_triangles)
        throw InputError(at(), "more than " + std::to_string(limits.max_triangles) + " triangles (the limit)");
      auto& f = b.faces[b.current];
      for (std::size_t i = 1; i + 1 < poly.size(); ++i) f.insert(f.end(), {poly[0], poly[i], poly[i + 1]});
    } else if (key == "o" || key == "g") {
      const std::string name(trim(rest));
      b.current = b.element(name.empty() ? "default" : name, line_no);
    } else if (key == "usemtl") {
      if (b.current == static_cast<std::size_t>(-1)) b.current = b.element("default", line_no);
      if (!b.has_material[b.current]) {
        b.model.elements[b.current].material = std::string(trim(rest));
        b.has_material[b.current] = true;
      }
    }
  }
  // Compact each element's vertices, in order of first use.
  std::vector<std::uint32_t> local(b.vertices.size(), UINT32_MAX);
  for (std::size_t k = 0; k < b.model.elements.size(); ++k) {
    Element& e = b.model.elements[k];
    for (const std::uint32_t g : b.faces[k]) {
      if (local[g] == UINT32_MAX) {
        local[g] = static_cast<std::uint32_t>(e.positions.size());
        e.positions.push_back(b.vertices[g]);
      }
      e.triangles.push_back(local[g]);
    }
    for (const std::uint32_t g : b.faces[k]) local[g] = UINT32_MAX;
  }
  b.model.up = up;
  return std::move(b.model);
}

std::size_t check_and_clean(Element& e, const std::string& where, double max_coordinate) {
  for (std::size_t i = 0; i < e.positions.size(); ++i)
    for (const double c : e.positions[i]) {
      if (!std::isfinite(c))
        throw InputError(where,
                         "element '" + e.name + "': vertex " + std::to_string(i) + ": coordinate is NaN or infinite");
      if (std::abs(c) > max_coordinate) {
        char text[64];
        std::snprintf(text, sizeof text, "%g is beyond the limit of %g", c, max_coordinate);
        throw InputError(
            where, "element '" + e.name + "': vertex " + std::to_string(i) + ": coordinate " + text + " model units");
      }
    }
  std::vector<std::uint32_t> kept;
  kept.reserve(e.triangles.size());
  std::size_t dropped = 0;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    const std::uint32_t a = e.triangles[t], b = e.triangles[t + 1], c = e.triangles[t + 2];
    if (a >= e.positions.size() || b >= e.positions.size() || c >= e.positions.size())
      throw InputError(where, "element '" + e.name + "': vertex index out of range");
    const Vec3 &pa = e.positions[a], &pb = e.positions[b], &pc = e.positions[c];
    const Vec3 u{pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]}, v{pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
    const Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (a == b || b == c || a == c || !(n2 > 0.0)) {
      ++dropped;
      continue;
    }
    kept.insert(kept.end(), {a, b, c});
  }
  e.triangles = std::move(kept);
  return dropped;
}

}  // namespace detail

namespace {

struct Cell {
  long long x, y, z;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9e3779b97f4a7c15ULL;
    h ^= static_cast<std::uint64_t>(c.y) * 0xc2b2ae3d27d4eb4fULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.z) * 0x165667b19e3779f9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// Welded index of every vertex: the first earlier vertex within `tol` (grid of
// cell size tol, 27 neighbouring cells searched), else itself.
std::vector<std::uint32_t> weld_map(const std::vector<Vec3>& pts, double tol) {
  std::vector<std::uint32_t> rep(pts.size());
  if (!(tol > 0.0)) {
    std::iota(rep.begin(), rep.end(), 0u);
    return rep;
  }
  std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(pts.size());
  const double tol2 = tol * tol;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    const Cell c{static_cast<long long>(std::floor(pts[i][0] / tol)),
                 static_cast<long long>(std::floor(pts[i][1] / tol)),
                 static_cast<long long>(std::floor(pts[i][2] / tol))};
    std::uint32_t found = i;
    for (long long dx = -1; dx <= 1 && found == i; ++dx)
      for (long long dy = -1; dy <= 1 && found == i; ++dy)
        for (long long dz = -1; dz <= 1 && found == i; ++dz) {
          const auto it = grid.find(Cell{c.x + dx, c.y + dy, c.z + dz});
          if (it == grid.end()) continue;
          for (const std::uint32_t j : it->second) {
            const double d0 = pts[i][0] - pts[j][0], d1 = pts[i][1] - pts[j][1], d2 = pts[i][2] - pts[j][2];
            if (d0 * d0 + d1 * d1 + d2 * d2 <= tol2) {
              found = j;
              break;
            }
          }
        }
    rep[i] = found;
    if (found == i) grid[c].push_back(i);
  }
  return rep;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

Element weld(const Element& e, double tolerance) {
  const std::vector<std::uint32_t> rep = weld_map(e.positions, tolerance);
  Element out;
  out.id = e.id;
  out.name = e.name;
  out.material = e.material;
  out.label = e.label;
  std::vector<std::uint32_t> local(e.positions.size(), UINT32_MAX);
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    std::uint32_t v[3];
    for (int k = 0; k < 3; ++k) v[k] = rep[e.triangles[t + k]];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    for (const std::uint32_t g : v) {
      if (local[g] == UINT32_MAX) {
        local[g] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(e.positions[g]);
      }
      out.triangles.push_back(local[g]);
    }
  }
  return out;
}

std::vector<Element> split_components(const Element& e, double tolerance) {
  const Element w = weld(e, tolerance);
  std::vector<std::uint32_t> parent(w.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t t = 0; t + 2 < w.triangles.size(); t += 3) {
    const std::uint32_t a = find_root(parent, w.triangles[t]);
    for (int k = 1; k < 3; ++k) {
      const std::uint32_t b = find_root(parent, w.triangles[t + k]);
      if (a != b) parent[b] = a;
    }
  }
  std::unordered_map<std::uint32_t, std::size_t> component;  // root -> output index
  std::vector<std::vector<std::uint32_t>> tris;
  for (std::size_t t = 0; t + 2 < w.triangles.size(); t += 3) {
    const auto [it, fresh] = component.try_emplace(find_root(parent, w.triangles[t]), tris.size());
    if (fresh) tris.emplace_back();
    tris[it->second].insert(tris[it->second].end(), w.triangles.begin() + t, w.triangles.begin() + t + 3);
  }
  if (tris.size() <= 1) return {w};
  std::vector<Element> out(tris.size());
  std::vector<std::uint32_t> local(w.positions.size(), UINT32_MAX);
  for (std::size_t k = 0; k < tris.size(); ++k) {
    Element& c = out[k];
    c.id = e.id;
    c.name = e.name + "#" + std::to_string(k);
    c.material = e.material;
    c.label = e.label;
    for (const std::uint32_t g : tris[k]) {
      if (local[g] == UINT32_MAX) {
        local[g] = static_cast<std::uint32_t>(c.positions.size());
        c.positions.push_back(w.positions[g]);
      }
      c.triangles.push_back(local[g]);
    }
  }
  return out;
}

Model read_model(const std::string& path, ElementMode mode, Up up, double weld_tolerance) {
  return read_model(path, ReadOptions{}, mode, up == Up::y ? UpChoice::y : UpChoice::z, weld_tolerance);
}

Model read_model(const std::string& path, ElementMode mode, UpChoice up, double weld_tolerance,
                 std::optional<UpGuess>* guess) {
  return read_model(path, ReadOptions{}, mode, up, weld_tolerance, guess);
}

Model read_model(const std::string& path, const ReadOptions& options, ElementMode mode, UpChoice up,
                 double weld_tolerance, std::optional<UpGuess>* guess) {
  if (guess) guess->reset();
  check_input_file(path);  // a folder, FIFO or device is refused before it is opened
  const std::string ext = lower_extension(path);
  const Up given = up == UpChoice::y ? Up::y : Up::z;  // automatic: the file's own coordinates first
  Model model;
  bool split = mode == ElementMode::components, gltf = false;
  if (ext == ".obj") {
    model = detail::parse_obj(read_file(path), path, given, options);
  } else if (ext == ".gltf" || ext == ".glb") {
    model = detail::read_gltf(path, options);
    gltf = true;
  } else if (ext == ".ply" || ext == ".off") {
    model = detail::read_openmesh(path, given, options);
    split = split || mode == ElementMode::automatic;
  } else {
    throw InputError(path, "unknown mesh format '" + ext + "' (expected .obj, .gltf, .glb, .ply or .off)");
  }
  model.source = path;
  for (Element& e : model.elements)
    model.dropped_degenerate += detail::check_and_clean(e, path, options.max_coordinate);
  if (up == UpChoice::automatic && !gltf) {
    // The turn is exact (a permutation and a negation), and dropping
    // degenerate faces does not depend on it: the model equals one read with
    // the chosen axis given.
    const UpGuess g = guess_up(model);
    if (g.up == Up::y) turn_y_up(model);
    if (guess) *guess = g;
  }
  std::vector<Element> kept;
  for (Element& e : model.elements) {
    if (e.triangles.empty()) continue;
    if (split) {
      for (Element& c : split_components(e, weld_tolerance)) kept.push_back(std::move(c));
    } else {
      kept.push_back(std::move(e));
    }
  }
  if (kept.empty()) throw InputError(path, "model has no triangles");
  for (std::size_t i = 0; i < kept.size(); ++i) kept[i].id = static_cast<std::uint32_t>(i);
  model.elements = std::move(kept);
  return model;
}

ElementMode parse_element_mode(const std::string& s) {
  if (s == "automatic") return ElementMode::automatic;
  if (s == "nodes") return ElementMode::nodes;
  if (s == "groups") return ElementMode::groups;
  if (s == "components") return ElementMode::components;
  throw UsageError("--elements", "expected nodes, groups or components, got '" + s + "'");
}

Up parse_up(const std::string& s) {
  if (s == "y") return Up::y;
  if (s == "z") return Up::z;
  throw UsageError("--up", "expected y or z, got '" + s + "'");
}

UpChoice parse_up_choice(const std::string& s) {
  if (s == "auto") return UpChoice::automatic;
  if (s == "y") return UpChoice::y;
  if (s == "z") return UpChoice::z;
  throw UsageError("--up", "expected auto, y or z, got '" + s + "'");
}

const char* up_name(Up up) { return up == Up::y ? "y" : "z"; }

}  // namespace gf::mesh
