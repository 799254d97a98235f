// io/gltf.h over tinygltf: the only file that includes tiny_gltf.h. Images
// are never read or written here, so stb is left out. nlohmann/json comes
// first so that tinygltf does not include it with hidden visibility.
#include <nlohmann/json.hpp>

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "io/gltf.h"

namespace gf::io::gltf {

int Scene::add_material(Material m) {
  materials.push_back(std::move(m));
  return static_cast<int>(materials.size()) - 1;
}
int Scene::add_mesh(Mesh m) {
  meshes.push_back(std::move(m));
  return static_cast<int>(meshes.size()) - 1;
}
int Scene::add_node(Node n) {
  nodes.push_back(std::move(n));
  return static_cast<int>(nodes.size()) - 1;
}

void z_up_to_y_up(std::vector<float>& xyz) {
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const float y = xyz[i + 1];
    xyz[i + 1] = xyz[i + 2];
    xyz[i + 2] = y == 0.0f ? 0.0f : -y;  // no negative zero: stable bytes
  }
}

std::array<double, 3> z_up_to_y_up(double x, double y, double z) { return {x, z, y == 0.0 ? 0.0 : -y}; }

double srgb_to_linear(int channel) {
  const double c = std::clamp(channel, 0, 255) / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

namespace {

tinygltf::Value to_value(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean:
      return tinygltf::Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: {
      const auto v = j.get<long long>();
      if (v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max())
        return tinygltf::Value(static_cast<int>(v));
      return tinygltf::Value(static_cast<double>(v));
    }
    case nlohmann::json::value_t::number_float:
      return tinygltf::Value(j.get<double>());
    case nlohmann::json::value_t::string:
      return tinygltf::Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      tinygltf::Value::Array a;
      for (const auto& e : j) a.push_back(to_value(e));
      return tinygltf::Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      tinygltf::Value::Object o;
      for (const auto& [k, v] : j.items()) o[k] = to_value(v);
      return tinygltf::Value(std::move(o));
    }
    default:
      return tinygltf::Value();
  }
}

class ModelBuilder {
 public:
  explicit ModelBuilder(tinygltf::Model& m) : m_(m) { m_.buffers.emplace_back(); }

  // A buffer view of `bytes` (padded to 4 bytes) and an accessor on it.
  int accessor(const void* data, std::size_t bytes, std::size_t count, int component, int type, int target) {
    auto& buf = m_.buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buf.size();
    view.byteLength = bytes;
    if (target) view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    m_.bufferViews.push_back(view);
    tinygltf::Accessor acc;
    acc.bufferView = static_cast<int>(m_.bufferViews.size()) - 1;
    acc.byteOffset = 0;
    acc.componentType = component;
    acc.count = count;
    acc.type = type;
    m_.accessors.push_back(acc);
    return static_cast<int>(m_.accessors.size()) - 1;
  }

  int floats(const std::vector<float>& v, int components, int type, int target, bool min_max) {
    const int a = accessor(v.data(), v.size() * sizeof(float), v.size() / components, TINYGLTF_COMPONENT_TYPE_FLOAT,
                           type, target);
    if (min_max) {
      std::vector<double> lo(components, std::numeric_limits<double>::infinity()), hi(components, -lo[0]);
      for (std::size_t i = 0; i < v.size(); ++i) {
        lo[i % components] = std::min(lo[i % components], double(v[i]));
        hi[i % components] = std::max(hi[i % components], double(v[i]));
      }
      m_.accessors[a].minValues = lo;
      m_.accessors[a].maxValues = hi;
    }
    return a;
  }

  int indices(const std::vector<std::uint32_t>& v) {
    return accessor(v.data(), v.size() * sizeof(std::uint32_t), v.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                    TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }

 private:
  tinygltf::Model& m_;
};

void check_primitive(const Primitive& p, const std::string& mesh) {
  const std::size_t n = p.positions.size() / 3;
  const bool ok = p.positions.size() % 3 == 0 && (p.normals.empty() || p.normals.size() == p.positions.size()) &&
                  (p.uv.empty() || p.uv.size() == 2 * n) && p.indices.size() % 3 == 0 &&
                  std::all_of(p.indices.begin(), p.indices.end(), [&](std::uint32_t i) { return i < n; });
  if (!ok) throw WriteError("glTF mesh '" + mesh + "'", "inconsistent primitive arrays");
}

}  // namespace

std::string write_glb(const Scene& scene) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = scene.generator;
  if (!scene.asset_extras.is_null()) model.asset.extras = to_value(scene.asset_extras);
  ModelBuilder b(model);

  for (const Material& in : scene.materials) {
    tinygltf::Material m;
    m.name = in.name;
    m.pbrMetallicRoughness.baseColorFactor = {in.colour[0], in.colour[1], in.colour[2], in.colour[3]};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = in.roughness;
    m.doubleSided = in.double_sided;
    model.materials.push_back(m);
  }

  std::vector<int> mesh_index(scene.meshes.size(), -1);
  for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
    const Mesh& in = scene.meshes[k];
    tinygltf::Mesh mesh;
    mesh.name = in.name;
    for (const Primitive& p : in.primitives) {
      if (p.positions.empty()) continue;
      if (p.mode == Mode::triangles && p.indices.empty()) continue;
      check_primitive(p, in.name);
      tinygltf::Primitive prim;
      prim.mode = p.mode == Mode::points ? TINYGLTF_MODE_POINTS : TINYGLTF_MODE_TRIANGLES;
      prim.attributes["POSITION"] = b.floats(p.positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      if (!p.normals.empty())
        prim.attributes["NORMAL"] = b.floats(p.normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      if (!p.uv.empty())
        prim.attributes["TEXCOORD_0"] = b.floats(p.uv, 2, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      if (!p.indices.empty()) prim.indices = b.indices(p.indices);
      if (p.material >= 0 && static_cast<std::size_t>(p.material) < scene.materials.size()) prim.material = p.material;
      mesh.primitives.push_back(prim);
    }
    if (mesh.primitives.empty()) continue;
    model.meshes.push_back(mesh);
    mesh_index[k] = static_cast<int>(model.meshes.size()) - 1;
  }

  bool instancing = false;
  for (const Node& in : scene.nodes) {
    tinygltf::Node n;
    n.name = in.name;
    if (in.mesh >= 0 && static_cast<std::size_t>(in.mesh) < mesh_index.size()) n.mesh = mesh_index[in.mesh];
    if (in.translation != std::array<double, 3>{0, 0, 0})
      n.translation = {in.translation[0], in.translation[1], in.translation[2]};
    n.children = in.children;
    if (!in.extras.is_null()) n.extras = to_value(in.extras);
    if (in.instances && in.instances->count() > 0 && n.mesh >= 0) {
      const Instances& inst = *in.instances;
      if (inst.rotations.size() != 4 * inst.count() || inst.scales.size() != 3 * inst.count())
        throw WriteError("glTF node '" + in.name + "'", "instance attributes differ in count");
      tinygltf::Value::Object attributes;
      attributes["TRANSLATION"] = tinygltf::Value(b.floats(inst.translations, 3, TINYGLTF_TYPE_VEC3, 0, false));
      attributes["ROTATION"] = tinygltf::Value(b.floats(inst.rotations, 4, TINYGLTF_TYPE_VEC4, 0, false));
      attributes["SCALE"] = tinygltf::Value(b.floats(inst.scales, 3, TINYGLTF_TYPE_VEC3, 0, false));
      tinygltf::Value::Object ext;
      ext["attributes"] = tinygltf::Value(std::move(attributes));
      n.extensions["EXT_mesh_gpu_instancing"] = tinygltf::Value(std::move(ext));
      instancing = true;
    }
    model.nodes.push_back(n);
  }
  if (instancing) model.extensionsUsed.push_back("EXT_mesh_gpu_instancing");

  tinygltf::Scene s;
  s.nodes = scene.roots;
  model.scenes.push_back(s);
  model.defaultScene = 0;
  // An empty buffer is not valid glTF: drop it when nothing was written.
  if (model.buffers[0].data.empty())
    model.buffers.clear();
  else
    while (model.buffers[0].data.size() % 4) model.buffers[0].data.push_back(0);

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw WriteError("glTF", "tinygltf could not serialise the scene");
  return out.str();
}

}  // namespace gf::io::gltf
