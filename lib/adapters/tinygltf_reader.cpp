// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 / GLB reading for mesh/read.h. TINYGLTF_IMPLEMENTATION lives in
// tinygltf_writer.cpp; the defines here must match it. nlohmann/json comes
// first, as there.
#include <nlohmann/json.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "mesh/formats.h"

namespace gf::mesh::detail {

namespace {

using Mat4 = std::array<double, 16>;  // column-major, as glTF

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  return r;
}

// glTF 2.0 §5.25: matrix, or T * R * S.
Mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
    return m;
  }
  const double tx = n.translation.size() == 3 ? n.translation[0] : 0, ty = n.translation.size() == 3 ? n.translation[1] : 0,
               tz = n.translation.size() == 3 ? n.translation[2] : 0;
  double x = 0, y = 0, z = 0, w = 1;
  if (n.rotation.size() == 4) x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
  const double sx = n.scale.size() == 3 ? n.scale[0] : 1, sy = n.scale.size() == 3 ? n.scale[1] : 1,
               sz = n.scale.size() == 3 ? n.scale[2] : 1;
  const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - z * w), r02 = 2 * (x * z + y * w);
  const double r10 = 2 * (x * y + z * w), r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - x * w);
  const double r20 = 2 * (x * z - y * w), r21 = 2 * (y * z + x * w), r22 = 1 - 2 * (x * x + y * y);
  return {r00 * sx, r10 * sx, r20 * sx, 0, r01 * sy, r11 * sy, r21 * sy, 0, r02 * sz, r12 * sz, r22 * sz, 0, tx, ty, tz, 1};
}

const unsigned char* accessor_data(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t element_size,
                                   std::size_t& stride, const std::string& where) {
  if (a.sparse.isSparse) throw InputError(where, "sparse accessors are not supported");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size()))
    throw InputError(where, "accessor without a valid buffer view");
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) throw InputError(where, "buffer view without a buffer");
  const auto& data = m.buffers[v.buffer].data;
  stride = v.byteStride ? v.byteStride : element_size;
  const std::size_t start = v.byteOffset + a.byteOffset;
  const std::size_t need = a.count == 0 ? 0 : start + stride * (a.count - 1) + element_size;
  if (need > data.size() || a.byteOffset + (a.count ? stride * (a.count - 1) + element_size : 0) > v.byteLength)
    throw InputError(where, "accessor runs past its buffer");
  return data.data() + start;
}

struct Reader {
  const tinygltf::Model& m;
  const std::string& where;
  Model out;
  std::vector<int> on_path;  // cycle guard

  void visit(int node, const Mat4& parent) {
    if (node < 0 || node >= static_cast<int>(m.nodes.size())) throw InputError(where, "node index out of range");
    if (std::find(on_path.begin(), on_path.end(), node) != on_path.end())
      throw InputError(where, "node hierarchy has a cycle at node " + std::to_string(node));
    on_path.push_back(node);
    const tinygltf::Node& n = m.nodes[node];
    const Mat4 world = multiply(parent, local_matrix(n));
    if (n.mesh >= 0) {
      if (n.mesh >= static_cast<int>(m.meshes.size())) throw InputError(where, "mesh index out of range");
      const tinygltf::Mesh& mesh = m.meshes[n.mesh];
      const std::string base = !n.name.empty() ? n.name : !mesh.name.empty() ? mesh.name : "node-" + std::to_string(node);
      // extras.label (as mesh/write.h writes it) labels every primitive of the node.
      std::string label;
      if (n.extras.IsObject() && n.extras.Has("label") && n.extras.Get("label").IsString())
        label = n.extras.Get("label").Get<std::string>();
      for (std::size_t k = 0; k < mesh.primitives.size(); ++k)
        add_primitive(mesh.primitives[k], world, mesh.primitives.size() > 1 ? base + ".p" + std::to_string(k) : base,
                      label);
    }
    for (const int c : n.children) visit(c, world);
    on_path.pop_back();
  }

  void add_primitive(const tinygltf::Primitive& p, const Mat4& w, const std::string& name, const std::string& label) {
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP && p.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      ++out.skipped_primitives;
      return;
    }
    const auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) {
      ++out.skipped_primitives;
      return;
    }
    if (pos->second < 0 || pos->second >= static_cast<int>(m.accessors.size()))
      throw InputError(where, "POSITION accessor out of range");
    const tinygltf::Accessor& pa = m.accessors[pos->second];
    if (pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa.type != TINYGLTF_TYPE_VEC3)
      throw InputError(where, "'" + name + "': POSITION must be float VEC3");
    Element e;
    e.name = name;
    e.label = label;
    if (p.material >= 0 && p.material < static_cast<int>(m.materials.size())) e.material = m.materials[p.material].name;
    std::size_t stride = 0;
    const unsigned char* src = accessor_data(m, pa, 12, stride, where);
    e.positions.resize(pa.count);
    for (std::size_t i = 0; i < pa.count; ++i) {
      float f[3];
      std::memcpy(f, src + i * stride, sizeof f);
      const double x = f[0], y = f[1], z = f[2];
      const double wx = w[0] * x + w[4] * y + w[8] * z + w[12];
      const double wy = w[1] * x + w[5] * y + w[9] * z + w[13];
      const double wz = w[2] * x + w[6] * y + w[10] * z + w[14];
      e.positions[i] = {wx, wz == 0.0 ? 0.0 : -wz, wy};  // y up to z up
    }
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
      if (p.indices >= static_cast<int>(m.accessors.size())) throw InputError(where, "index accessor out of range");
      const tinygltf::Accessor& ia = m.accessors[p.indices];
      const int size = ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT     ? 4
                       : ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                       : ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1
                                                                                    : 0;
      if (size == 0 || ia.type != TINYGLTF_TYPE_SCALAR) throw InputError(where, "'" + name + "': bad index accessor type");
      const unsigned char* is = accessor_data(m, ia, size, stride, where);
      idx.resize(ia.count);
      for (std::size_t i = 0; i < ia.count; ++i) {
        const unsigned char* q = is + i * stride;
        if (size == 4) {
          std::uint32_t v;
          std::memcpy(&v, q, 4);
          idx[i] = v;
        } else if (size == 2) {
          std::uint16_t v;
          std::memcpy(&v, q, 2);
          idx[i] = v;
        } else {
          idx[i] = *q;
        }
      }
    } else {
      idx.resize(pa.count);
      for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    for (const std::uint32_t i : idx)
      if (i >= e.positions.size()) throw InputError(where, "'" + name + "': vertex index out of range");
    if (p.mode == TINYGLTF_MODE_TRIANGLES) {
      idx.resize(idx.size() / 3 * 3);
      e.triangles = std::move(idx);
    } else {
      for (std::size_t i = 2; i < idx.size(); ++i) {
        if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN)
          e.triangles.insert(e.triangles.end(), {idx[0], idx[i - 1], idx[i]});
        else if (i % 2 == 0)
          e.triangles.insert(e.triangles.end(), {idx[i - 2], idx[i - 1], idx[i]});
        else
          e.triangles.insert(e.triangles.end(), {idx[i - 1], idx[i - 2], idx[i]});
      }
    }
    out.elements.push_back(std::move(e));
  }
};

bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;  // geometry only: textures are not needed
}

}  // namespace

Model read_gltf(const std::string& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(ignore_image, nullptr);
  tinygltf::Model m;
  std::string err, warn;
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw InputError(path, "cannot read glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
  Reader r{m, path, {}, {}};
  std::vector<int> roots;
  if (!m.scenes.empty()) {
    const int s = m.defaultScene >= 0 && m.defaultScene < static_cast<int>(m.scenes.size()) ? m.defaultScene : 0;
    roots = m.scenes[s].nodes;
  } else {
    std::vector<bool> child(m.nodes.size(), false);
    for (const auto& n : m.nodes)
      for (const int c : n.children)
        if (c >= 0 && c < static_cast<int>(child.size())) child[c] = true;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  for (const int n : roots) r.visit(n, identity());
  r.out.up = Up::y;
  return std::move(r.out);
}

}  // namespace gf::mesh::detail
