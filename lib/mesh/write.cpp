// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/write.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "core/error.h"
#include "io/gltf.h"

namespace gf::mesh {

namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

// No negative zero: stable bytes.
double clean(double v) { return v == 0.0 ? 0.0 : v; }

}  // namespace

std::string write_obj(const Model& model, const ObjWriteOptions& options) {
  std::string out;
  if (!options.header.empty()) {
    std::size_t b = 0;
    while (b <= options.header.size()) {
      const std::size_t e = std::min(options.header.find('\n', b), options.header.size());
      out += "# " + options.header.substr(b, e - b) + "\n";
      b = e + 1;
    }
  }
  if (!options.mtllib.empty()) out += "mtllib " + one_line(options.mtllib) + "\n";
  char buf[128];
  for (const Element& e : model.elements) {
    out += "g " + one_line(e.name) + "\n";
    if (!e.material.empty()) out += "usemtl " + one_line(e.material) + "\n";
    for (const Vec3& p : e.positions) {
      const Vec3 q = options.up == Up::y ? Vec3{p[0], p[2], -p[1]} : p;
      std::snprintf(buf, sizeof buf, "v %.6f %.6f %.6f\n", clean(q[0]), clean(q[1]), clean(q[2]));
      out += buf;
    }
    // Relative indices: -1 is the element's last vertex.
    const long long n = static_cast<long long>(e.positions.size());
    for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
      std::snprintf(buf, sizeof buf, "f %lld %lld %lld\n", e.triangles[t] - n, e.triangles[t + 1] - n,
                    e.triangles[t + 2] - n);
      out += buf;
    }
  }
  return out;
}

std::string write_mtl(const Model& model) {
  std::set<std::string> names;
  for (const Element& e : model.elements)
    if (!e.material.empty()) names.insert(one_line(e.material));
  std::string out;
  for (const std::string& n : names) out += "newmtl " + n + "\nKd 0.700000 0.700000 0.700000\n\n";
  return out;
}

std::string write_glb(const Model& model, const std::string& generator,
                      const std::vector<nlohmann::json>& node_extras) {
  if (!node_extras.empty() && node_extras.size() != model.elements.size())
    throw InputError("write_glb", "node extras for " + std::to_string(node_extras.size()) + " of " +
                                      std::to_string(model.elements.size()) + " elements");
  io::gltf::Scene scene;
  scene.generator = generator;
  std::map<std::string, int> materials;
  for (const Element& e : model.elements) {
    io::gltf::Primitive prim;
    if (!e.material.empty()) {
      const auto [it, fresh] = materials.try_emplace(e.material, -1);
      if (fresh) it->second = scene.add_material(io::gltf::Material{e.material});
      prim.material = it->second;
    }
    Vec3 lo = e.positions.empty() ? Vec3{0, 0, 0} : e.positions[0], hi = lo;
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    const Vec3 c{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    prim.positions.reserve(e.positions.size() * 3);
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) prim.positions.push_back(static_cast<float>(p[k] - c[k]));
    io::gltf::z_up_to_y_up(prim.positions);
    prim.indices = e.triangles;
    io::gltf::Mesh mesh;
    mesh.name = e.name;
    mesh.primitives.push_back(std::move(prim));
    io::gltf::Node node;
    node.name = e.name;
    node.mesh = scene.add_mesh(std::move(mesh));
    node.translation = io::gltf::z_up_to_y_up(c[0], c[1], c[2]);
    node.extras = nlohmann::json{{"id", e.id}};
    if (!e.label.empty()) node.extras["label"] = e.label;
    if (!node_extras.empty() && node_extras[&e - model.elements.data()].is_object())
      for (const auto& [k, v] : node_extras[&e - model.elements.data()].items()) node.extras[k] = v;
    scene.roots.push_back(scene.add_node(std::move(node)));
  }
  return io::gltf::write_glb(scene);
}

}  // namespace gf::mesh
