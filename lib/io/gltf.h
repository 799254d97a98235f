// A small glTF 2.0 scene builder and binary (GLB) writer.
//
// The scene is plain data; write_glb (adapters/tinygltf_writer.cpp) turns it
// into GLB bytes in memory: one buffer (the BIN chunk), one buffer view per
// accessor, every view 4-byte aligned, POSITION accessors with min/max,
// indices as UNSIGNED_INT. Primitives without vertices are left out, so is
// a mesh without primitives (its nodes keep no mesh). Node instances are
// written with EXT_mesh_gpu_instancing (listed in extensionsUsed; a viewer
// without it shows the node's mesh once). Materials are metallic-roughness
// with a constant base colour (linear RGBA, 0..1).
//
// Coordinates are glTF's: metres, y up, right-handed (x east, y up, z south
// for a scene built from east/north/up data, see z_up_to_y_up). The output
// depends only on the scene: no timestamps, objects with sorted keys.
// Throws WriteError when tinygltf fails to serialise.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gf::io::gltf {

struct Material {
  std::string name;
  std::array<double, 4> colour{0.5, 0.5, 0.5, 1.0};  // linear RGBA
  double roughness = 0.9;
  bool double_sided = false;
};

enum class Mode { triangles, points };

struct Primitive {
  Mode mode = Mode::triangles;
  std::vector<float> positions;        // xyz
  std::vector<float> normals;          // xyz unit, or empty
  std::vector<float> uv;               // uv, or empty
  std::vector<std::uint32_t> indices;  // triangles; empty for points
  int material = -1;                   // index into Scene::materials, -1 = default
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

// EXT_mesh_gpu_instancing attributes; all three have one entry per instance.
struct Instances {
  std::vector<float> translations;  // xyz
  std::vector<float> rotations;     // unit quaternions xyzw
  std::vector<float> scales;        // xyz
  std::size_t count() const { return translations.size() / 3; }
};

struct Node {
  std::string name;
  int mesh = -1;
  std::array<double, 3> translation{0, 0, 0};
  std::vector<int> children;
  nlohmann::json extras;  // written when not null
  std::optional<Instances> instances;
};

struct Scene {
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Node> nodes;
  std::vector<int> roots;       // nodes of the one scene
  std::string generator;        // asset.generator
  nlohmann::json asset_extras;  // asset.extras when not null

  int add_material(Material m);
  int add_mesh(Mesh m);
  int add_node(Node n);  // does not make it a root
};

// East/north/up triples (z up) to glTF's y up in place: (x, y, z) -> (x, z, -y).
void z_up_to_y_up(std::vector<float>& xyz);
std::array<double, 3> z_up_to_y_up(double x, double y, double z);

// sRGB 0..255 to a linear colour factor 0..1.
double srgb_to_linear(int channel);

std::string write_glb(const Scene& scene);

}  // namespace gf::io::gltf
