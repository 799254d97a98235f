// SPDX-License-Identifier: GPL-3.0-or-later
// read_model (mesh/read.h) on hostile and malformed files, built here at run
// time: every one is an InputError naming the feature, never a crash, a
// hang, a huge allocation, a read outside the model's folder or a silent
// loss; and files that are fine still read.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "core/error.h"
#include "mesh/read.h"

namespace fs = std::filesystem;
using gf::mesh::Model;
using gf::mesh::read_model;
using gf::mesh::ReadOptions;
using Json = nlohmann::json;

namespace {

// A folder of its own per test.
fs::path dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = gf_test::temp_dir("hostile") / (std::string(info->test_suite_name()) + "-" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write(const fs::path& p, const std::string& bytes) {
  gf_test::write_bytes(p, bytes);
  return p;
}

std::string le32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string be32(std::uint32_t v) {
  const char b[4] = {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  return std::string(b, 4);
}
std::string f32(float f, bool big = false) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  return big ? be32(v) : le32(v);
}

// One triangle's positions, 36 bytes.
std::string triangle() { return f32(0) + f32(0) + f32(0) + f32(1) + f32(0) + f32(0) + f32(0) + f32(1) + f32(0); }

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = std::uint32_t(static_cast<unsigned char>(in[i])) << 16 |
                            (i + 1 < in.size() ? std::uint32_t(static_cast<unsigned char>(in[i + 1])) << 8 : 0) |
                            (i + 2 < in.size() ? std::uint32_t(static_cast<unsigned char>(in[i + 2])) : 0);
    out += t[n >> 18 & 63];
    out += t[n >> 12 & 63];
    out += i + 1 < in.size() ? t[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? t[n & 63] : '=';
  }
  return out;
}

std::string data_uri() { return "data:application/octet-stream;base64," + base64(triangle()); }

// A glTF document with one triangle mesh in buffer 0 (`uri`, or none for a
// GLB) and one node using it.
Json gltf(const std::string& uri) {
  Json buffer = {{"byteLength", 36}};
  if (!uri.empty()) buffer["uri"] = uri;
  return {{"asset", {{"version", "2.0"}}},
          {"buffers", Json::array({buffer})},
          {"bufferViews", Json::array({{{"buffer", 0}, {"byteLength", 36}}})},
          {"accessors", Json::array({{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}})},
          {"meshes", Json::array({{{"primitives", Json::array({{{"attributes", {{"POSITION", 0}}}}})}}})},
          {"nodes", Json::array({{{"mesh", 0}}})},
          {"scenes", Json::array({{{"nodes", Json::array({0})}}})},
          {"scene", 0}};
}

std::string glb(const std::string& json, const std::string& bin) {
  std::string j = json;
  while (j.size() % 4) j += ' ';
  const std::string body = le32(std::uint32_t(j.size())) + "JSON" + j +
                           (bin.empty() ? "" : le32(std::uint32_t(bin.size())) + "BIN" + '\0' + bin);
  return "glTF" + le32(2) + le32(std::uint32_t(12 + body.size())) + body;
}

// The message of the InputError that reading `p` throws ("" if none).
std::string error_of(const fs::path& p, const ReadOptions& options = {}) {
  try {
    read_model(p.string(), options);
  } catch (const gf::InputError& e) {
    return std::string(e.where()) + ": " + e.what();
  }
  return "";
}

#define EXPECT_REFUSED(path, text)                                                        \
  do {                                                                                    \
    const std::string message_ = error_of(path);                                          \
    EXPECT_NE(message_.find(text), std::string::npos) << "message: '" << message_ << "'"; \
  } while (0)

const std::string ply_ascii_head =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string ply_binary_head(bool big) {
  return std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string ply_binary_triangle(bool big, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::string v;
  for (const float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) v += f32(f, big);
  const auto i32 = [&](std::uint32_t x) { return big ? be32(x) : le32(x); };
  return ply_binary_head(big) + v + '\3' + i32(a) + i32(b) + i32(c);
}

}  // namespace

// ---- glTF node hierarchy ------------------------------------------------------

TEST(ReadHostileGltf, DeepNodeChainReadsWithoutRecursion) {
  Json doc = gltf(data_uri());
  Json nodes = Json::array();
  const int n = 200000;
  for (int i = 0; i + 1 < n; ++i) nodes.push_back({{"children", Json::array({i + 1})}});
  nodes.push_back({{"mesh", 0}, {"name", "leaf"}});
  doc["nodes"] = nodes;
  const fs::path p = write(dir() / "chain.gltf", doc.dump());
  const Model m = read_model(p.string());
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.elements[0].name, "leaf");

  doc["nodes"][n - 1]["children"] = Json::array({0});  // and a cycle at its end
  EXPECT_REFUSED(write(dir() / "cycle.gltf", doc.dump()), "node hierarchy has a cycle at node 0");
}

TEST(ReadHostileGltf, DagIsCountedBeforeItIsExpanded) {
  Json doc = gltf(data_uri());
  Json nodes = Json::array();
  for (int i = 0; i < 40; ++i) nodes.push_back({{"children", Json::array({i + 1, i + 1})}});
  nodes.push_back({{"mesh", 0}});
  doc["nodes"] = nodes;
  EXPECT_REFUSED(write(dir() / "dag.gltf", doc.dump()),
                 "expands to 1099511627776 primitive instances, more than the limit of 1000000");

  // A small DAG still reads: one element per path.
  doc["nodes"] = Json::array({{{"children", Json::array({1, 1})}}, {{"children", Json::array({2, 2})}}, {{"mesh", 0}}});
  EXPECT_EQ(read_model(write(dir() / "small-dag.gltf", doc.dump()).string()).elements.size(), 4u);

  // Subtrees that make nothing are not walked: 8^12 empty instances.
  nodes = Json::array({{{"mesh", 0}, {"children", Json::array({1, 1, 1, 1, 1, 1, 1, 1})}}});
  for (int i = 1; i < 12; ++i)
    nodes.push_back({{"children", Json::array({i + 1, i + 1, i + 1, i + 1, i + 1, i + 1, i + 1, i + 1})}});
  nodes.push_back(Json::object());
  doc["nodes"] = nodes;
  EXPECT_EQ(read_model(write(dir() / "empty-dag.gltf", doc.dump()).string()).elements.size(), 1u);

  // Many empty children of an instanced node count as steps.
  Json many = Json::array();
  for (int i = 0; i < 100000; ++i) many.push_back(2);
  Json top = Json::array();
  for (int i = 0; i < 200; ++i) top.push_back(1);
  doc["nodes"] = Json::array({{{"children", top}}, {{"mesh", 0}, {"children", many}}, Json::object()});
  EXPECT_REFUSED(write(dir() / "steps.gltf", doc.dump()), "node instances, more than the limit of 10000000");

  ReadOptions few;
  few.max_vertices = 5;
  doc["nodes"] = Json::array({{{"children", Json::array({1, 1})}}, {{"mesh", 0}}});
  EXPECT_NE(error_of(write(dir() / "vertices.gltf", doc.dump()), few).find("expands to 6 vertices"), std::string::npos);
}

TEST(ReadHostileGltf, BadNodeMeshAndSceneIndices) {
  Json doc = gltf(data_uri());
  doc["nodes"] = Json::array({{{"mesh", 0}, {"children", Json::array({5})}}});
  EXPECT_REFUSED(write(dir() / "child.gltf", doc.dump()), "node 0: child 5 does not exist");
  doc["nodes"] = Json::array({{{"mesh", 3}}});
  EXPECT_REFUSED(write(dir() / "mesh.gltf", doc.dump()), "node 0: mesh 3 does not exist");
  doc["nodes"] = Json::array({{{"mesh", 0}}});
  doc["scenes"] = Json::array({{{"nodes", Json::array({0, 9})}}});
  EXPECT_REFUSED(write(dir() / "scene.gltf", doc.dump()), "scene 0: node 9 does not exist");
}

TEST(ReadHostileGltf, TransformsAndCoordinatesStayFinite) {
  Json doc = gltf(data_uri());
  doc["nodes"] = Json::array({{{"children", Json::array({1})}, {"scale", {1e300, 1e300, 1e300}}},
                              {{"mesh", 0}, {"scale", {1e300, 1e300, 1e300}}}});
  EXPECT_REFUSED(write(dir() / "inf.gltf", doc.dump()), "node 1: the transform is not finite");
  doc["nodes"] = Json::array({{{"mesh", 0}, {"name", "far"}, {"translation", {1e100, 0, 0}}}});
  EXPECT_REFUSED(write(dir() / "far.gltf", doc.dump()),
                 "element 'far': vertex 0: coordinate 1e+100 is beyond the limit of 1e+09");
  EXPECT_REFUSED(write(dir() / "far.obj", "v 0 0 0\nv 1 0 0\nv 0 2e9 0\nf 1 2 3\n"), "vertex 2: coordinate 2e+09");
  EXPECT_REFUSED(write(dir() / "far.ply", ply_ascii_head + "0 0 0\n1 0 0\n0 1e10 0\n3 0 1 2\n"), "coordinate 1e+10");
}

// ---- glTF JSON, GLB and accessors ---------------------------------------------

TEST(ReadHostileGltf, DeeplyNestedExtrasAreRefusedBeforeTinygltf) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string text = gltf(data_uri()).dump();
  text.insert(text.size() - 1, ",\"extras\":" + deep);
  EXPECT_REFUSED(write(dir() / "deep.gltf", text), "JSON nested deeper than 256 levels");
  std::string json = gltf("").dump();
  json.insert(json.size() - 1, ",\"extras\":" + deep);
  EXPECT_REFUSED(write(dir() / "deep.glb", glb(json, triangle())), "JSON nested deeper than 256 levels");

  Json doc = gltf(data_uri());
  doc["extras"] = Json::array();
  for (int i = 0; i < 200; ++i) doc["extras"].push_back(i);
  ReadOptions few;
  few.max_gltf_values = 100;
  EXPECT_NE(error_of(write(dir() / "values.gltf", doc.dump()), few).find("holds more than 100 values"),
            std::string::npos);
  EXPECT_EQ(read_model(write(dir() / "values.gltf", doc.dump()).string()).elements.size(), 1u);
}

TEST(ReadHostileGltf, GlbLengthsAreCheckedAgainstTheFile) {
  const std::string good = glb(gltf("").dump(), triangle());
  EXPECT_EQ(read_model(write(dir() / "good.glb", good).string()).elements.size(), 1u);

  std::string b = good;
  b.replace(8, 4, le32(1u << 30));
  EXPECT_REFUSED(write(dir() / "length.glb", b), "the header's length 1073741824 is not the file's size");
  b = good;
  b.replace(12, 4, le32(0x7ffffff0));
  EXPECT_REFUSED(write(dir() / "json.glb", b), "chunk 0 claims 2147483632 bytes");
  b = good;
  b.replace(good.size() - 36 - 8, 4, le32(40));  // the BIN chunk's length
  EXPECT_REFUSED(write(dir() / "bin.glb", b), "chunk 1 claims 40 bytes, but only 36 follow");
  b = good;
  b.replace(16, 4, std::string("BIN\0", 4));
  EXPECT_REFUSED(write(dir() / "type.glb", b), "the first chunk is not JSON");
  EXPECT_REFUSED(write(dir() / "short.glb", "glTF" + le32(2) + le32(16) + "abcd"), "shorter than its 12-byte header");
  Json doc = gltf("");
  doc["buffers"][0]["byteLength"] = 40;
  EXPECT_REFUSED(write(dir() / "buffer.glb", glb(doc.dump(), triangle())),
                 "byteLength 40 is more than the BIN chunk's 36");
}

TEST(ReadHostileGltf, AccessorsAreCheckedWithoutOverflow) {
  Json doc = gltf(data_uri());
  doc["accessors"][0]["count"] = std::uint64_t{1} << 62;
  EXPECT_REFUSED(
      write(dir() / "count.gltf", doc.dump()),
      "accessor 0: 4611686018427387904 elements of 12 bytes (stride 12) from byte 0 run past its buffer view 0");
  doc["accessors"][0]["count"] = 3;
  doc["accessors"][0]["byteOffset"] = std::uint64_t(-8);
  EXPECT_REFUSED(write(dir() / "offset.gltf", doc.dump()), "accessor 0:");
  doc["accessors"][0].erase("byteOffset");
  doc["bufferViews"][0]["byteOffset"] = std::uint64_t(-16);
  EXPECT_REFUSED(write(dir() / "view.gltf", doc.dump()),
                 "bufferView 0: bytes 18446744073709551600 + 36 run past buffer 0");
  doc["bufferViews"][0].erase("byteOffset");
  doc["bufferViews"][0]["buffer"] = 4;
  EXPECT_REFUSED(write(dir() / "viewbuffer.gltf", doc.dump()), "bufferView 0: no valid buffer");
  doc["bufferViews"][0]["buffer"] = 0;
  doc["accessors"].push_back(
      {{"bufferView", 0}, {"componentType", 5125}, {"count", std::uint64_t{1} << 62}, {"type", "SCALAR"}});
  doc["meshes"][0]["primitives"][0]["indices"] = 1;
  EXPECT_REFUSED(write(dir() / "indices.gltf", doc.dump()), "accessor 1: 4611686018427387904 elements of 4 bytes");
}

// ---- glTF URIs ------------------------------------------------------------------

TEST(ReadHostileGltf, BufferUrisStayInsideTheModelsFolder) {
  const fs::path d = dir();
  fs::create_directories(d / "model" / "sub");
  write(d / "x.bin", triangle());
  write(d / "model" / "in.bin", triangle());
  write(d / "model" / "sub" / "in sub.bin", triangle());
  const auto model = [&](const std::string& name, const std::string& uri) {
    return write(d / "model" / name, gltf(uri).dump());
  };
  // Fine: a file beside the model, in a subfolder (percent-encoded), a data: URI.
  EXPECT_EQ(read_model(model("in.gltf", "in.bin").string()).elements.size(), 1u);
  EXPECT_EQ(read_model(model("sub.gltf", "sub/in%20sub.bin").string()).elements.size(), 1u);
  EXPECT_EQ(read_model(model("data.gltf", data_uri()).string()).elements.size(), 1u);
  EXPECT_EQ(read_model(model("dots.gltf", "sub/../in.bin").string()).elements.size(), 1u);

  EXPECT_REFUSED(model("up.gltf", "../x.bin"), "buffer 0: uri '../x.bin' points outside the model's folder");
  EXPECT_REFUSED(model("enc.gltf", "%2e%2e%2fx.bin"), "uri '%2e%2e%2fx.bin' points outside the model's folder");
  EXPECT_REFUSED(model("abs.gltf", (d / "x.bin").string()), "is an absolute path");
  EXPECT_REFUSED(model("file.gltf", "file:///etc/passwd"), "uri 'file:///etc/passwd' is a file: URI");
  EXPECT_REFUSED(model("http.gltf", "https://example.com/x.bin"), "has the scheme 'https:'");
  EXPECT_REFUSED(model("bad.gltf", "in%zz.bin"), "malformed percent-encoding");
  EXPECT_REFUSED(model("nul.gltf", "in.bin%00.txt"), "malformed percent-encoding");
  EXPECT_REFUSED(model("none.gltf", ""), "buffer 0 has no uri");
  EXPECT_REFUSED(model("data-other.gltf", "data:text/csv,1,2,3"), "a data: URI other than base64");
  EXPECT_REFUSED(model("missing.gltf", "nothing.bin"), "no such file");
  EXPECT_REFUSED(model("data-long.gltf", data_uri() + data_uri().substr(37)),
                 "data: URI holds 72 bytes, but the buffer's byteLength is 36");
  EXPECT_REFUSED(model("data-bad.gltf", data_uri() + "!!"), "data: URI is not base64 after character 48");

  fs::create_symlink(d / "x.bin", d / "model" / "link.bin");
  EXPECT_REFUSED(model("link.gltf", "link.bin"), "uri 'link.bin' points outside the model's folder");
  fs::create_directory_symlink(d, d / "model" / "linkdir");
  EXPECT_REFUSED(model("linkdir.gltf", "linkdir/x.bin"), "points outside the model's folder");

  ASSERT_EQ(mkfifo((d / "model" / "fifo.bin").c_str(), 0600), 0);
  EXPECT_REFUSED(model("fifo.gltf", "fifo.bin"), "not a regular file");
  write(d / "model" / "long.bin", triangle() + "1234");
  EXPECT_REFUSED(model("size.gltf", "long.bin"), "has 40 bytes, but the buffer's byteLength is 36");

  // Allowed outside: relative, absolute, file: and links; never a FIFO or another scheme.
  ReadOptions allow;
  allow.allow_external_uris = true;
  EXPECT_EQ(read_model(model("up.gltf", "../x.bin").string(), allow).elements.size(), 1u);
  EXPECT_EQ(read_model(model("abs.gltf", (d / "x.bin").string()).string(), allow).elements.size(), 1u);
  EXPECT_EQ(read_model(model("file.gltf", "file://" + (d / "x.bin").string()).string(), allow).elements.size(), 1u);
  EXPECT_EQ(read_model(model("link.gltf", "link.bin").string(), allow).elements.size(), 1u);
  EXPECT_NE(error_of(model("fifo.gltf", "fifo.bin"), allow).find("not a regular file"), std::string::npos);
  EXPECT_NE(error_of(model("http.gltf", "http://x/y.bin"), allow).find("scheme 'http:'"), std::string::npos);
  EXPECT_NE(error_of(model("dev.gltf", "/dev/zero"), allow).find("not a regular file"), std::string::npos);

  ReadOptions small;
  small.max_data_uri_bytes = 16;
  EXPECT_NE(error_of(model("data.gltf", data_uri()), small).find("data: URI of 36 bytes, more than the limit of 16"),
            std::string::npos);
}

TEST(ReadHostileGltf, ImageUrisAreNeverOpened) {
  const fs::path d = dir();
  ASSERT_EQ(mkfifo((d / "texture.png").c_str(), 0600), 0);
  Json doc = gltf(data_uri());
  doc["images"] = Json::array({{{"uri", "texture.png"}}, {{"uri", "/dev/zero"}}, {{"uri", "../../etc/passwd"}}});
  EXPECT_EQ(read_model(write(d / "images.gltf", doc.dump()).string()).elements.size(),
            1u);  // a FIFO opened would block
}

TEST(ReadHostile, ModelPathMustBeARegularFile) {
  const fs::path d = dir();
  ASSERT_EQ(mkfifo((d / "model.obj").c_str(), 0600), 0);
  EXPECT_REFUSED(d / "model.obj", "not a regular file");
  EXPECT_REFUSED(fs::path("/dev/zero"), "not a regular file");
  fs::create_directory(d / "folder.gltf");
  EXPECT_REFUSED(d / "folder.gltf", "is a folder");
}

// ---- PLY / OFF ----------------------------------------------------------------

TEST(ReadHostilePly, CountsAreCheckedBeforeAnythingIsAllocated) {
  const fs::path d = dir();
  std::string head = ply_ascii_head;
  head.replace(head.find("vertex 3"), 8, "vertex 1000000000");
  EXPECT_REFUSED(write(d / "billion.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "PLY header line 3: 1000000000 vertices, more than the limit of 100000000");
  head = ply_ascii_head;
  head.replace(head.find("vertex 3"), 8, "vertex 50000000");
  EXPECT_REFUSED(write(d / "many.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "element 'vertex' declares 50000000 rows, more than the 26 bytes after the header can hold");
  std::string bin = ply_binary_head(false);
  bin.replace(bin.find("vertex 3"), 8, "vertex 4000000");
  EXPECT_REFUSED(write(d / "many-binary.ply", bin + triangle()), "declares 4000000 rows");
  EXPECT_REFUSED(write(d / "short.ply", ply_ascii_head + "0 0 0\n1 0 0\n0 1\n" + std::string(10, ' ')),
                 "the file ends in element 'vertex', row 2 of 3");
  EXPECT_REFUSED(write(d / "extra.ply", ply_ascii_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"),
                 "data after the last element (line 14)");
  bin = ply_binary_head(false);
  bin.replace(bin.find("uchar int"), 9, "int int");
  EXPECT_REFUSED(write(d / "list.ply", bin + triangle() + le32(1u << 30) + le32(0) + le32(1) + le32(2)),
                 "list 'vertex_indices' of 1073741824 values runs past the end of the file");
  EXPECT_REFUSED(write(d / "negative-list.ply", bin + triangle() + le32(std::uint32_t(-5))),
                 "has the negative length -5");
}

TEST(ReadHostilePly, GarbageAndMissingEndHeaderNeverHang) {
  const fs::path d = dir();
  std::string garbage = "ply\n";
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919) % 256);
  EXPECT_REFUSED(write(d / "garbage.ply", garbage), "PLY header line");
  EXPECT_REFUSED(write(d / "notply.ply", "plx\nformat ascii 1.0\n"), "not a PLY file");
  EXPECT_REFUSED(write(d / "format.ply", "ply\nformat binary 1.0\nend_header\n"), "format 'binary' is not ascii");
  EXPECT_REFUSED(write(d / "version.ply", "ply\nformat ascii 2.0\nend_header\n"), "format version '2.0' is not 1.0");
  std::string comments = "ply\nformat ascii 1.0\n";
  while (comments.size() < 70000) comments += "comment no end in sight\n";
  EXPECT_REFUSED(write(d / "long.ply", comments), "no end_header line in the first 65536 bytes");
  EXPECT_REFUSED(write(d / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"),
                 "the header has no end_header line");
  EXPECT_REFUSED(write(d / "oneline.ply", "ply\nformat ascii 1.0\n" + std::string(100000, 'x')), "first 65536 bytes");
  EXPECT_REFUSED(write(d / "keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n"),
                 "unknown header keyword 'elemnt'");
  EXPECT_REFUSED(write(d / "orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
                 "a property before any element");
  EXPECT_REFUSED(write(d / "type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
                 "unknown property type");
}

TEST(ReadHostilePly, FaceIndicesAreCheckedAsciiAndBinary) {
  const fs::path d = dir();
  const std::string expected = "face 0 uses vertex 7, but the file has 3 vertices";
  EXPECT_REFUSED(write(d / "ascii.ply", ply_ascii_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), expected);
  EXPECT_REFUSED(write(d / "le.ply", ply_binary_triangle(false, 0, 1, 7)), expected);
  EXPECT_REFUSED(write(d / "be.ply", ply_binary_triangle(true, 0, 1, 7)), expected);
  EXPECT_REFUSED(write(d / "negative.ply", ply_ascii_head + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                 "face 0 has the negative vertex index -1");
  EXPECT_REFUSED(write(d / "negative-binary.ply", ply_binary_triangle(false, 0, std::uint32_t(-1), 2)),
                 "face 0 has the negative vertex index -1");
  EXPECT_REFUSED(write(d / "float.ply", ply_ascii_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n"),
                 "is '2.5', not a vertex index");
  EXPECT_REFUSED(write(d / "nan.ply", ply_ascii_head + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
                 "'z' is 'nan', not a finite number");
  EXPECT_REFUSED(write(d / "big.ply", ply_ascii_head + "0 0 0\n1 0 1e39\n0 1 0\n3 0 1 2\n"), "'z' is '1e39'");

  // Fine files read: little and big endian, faces OpenMesh leaves out are counted.
  EXPECT_EQ(read_model(write(d / "good-le.ply", ply_binary_triangle(false, 0, 1, 2)).string()).elements.size(), 1u);
  EXPECT_EQ(read_model(write(d / "good-be.ply", ply_binary_triangle(true, 0, 1, 2)).string()).elements.size(), 1u);
  std::string head = ply_ascii_head;
  head.replace(head.find("face 1"), 6, "face 3");
  const Model m =
      read_model(write(d / "degenerate.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 0 1\n2 0 1\n").string());
  EXPECT_EQ(m.dropped_degenerate, 2u);
  EXPECT_EQ(m.elements.at(0).triangle_count(), 1u);
}

TEST(ReadHostilePly, LayoutsOpenMeshWouldMisreadAreRefused) {
  const fs::path d = dir();
  const std::string tail = "end_header\n0 0 0 1 5\n1 0 0 1 5\n0 1 0 1 5\n3 0 1 2\n";
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  EXPECT_REFUSED(write(d / "vlist.ply", head +
                                            "property list uchar float extra\nelement face 1\n"
                                            "property list uchar int vertex_indices\n" +
                                            tail),
                 "OpenMesh does not read list property 'extra' of element 'vertex'");
  EXPECT_REFUSED(
      write(d / "order.ply", head + "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n1 3 0 1 2\n"),
      "must be the element's first property");
  EXPECT_REFUSED(write(d / "count.ply", head + "element face 1\nproperty list uint int vertex_indices\nend_header\n"),
                 "list count type 'uint' is not read");
  EXPECT_REFUSED(write(d / "noz.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                       "end_header\n0 0\n"),
                 "element 'vertex' has no property 'z'");
  EXPECT_REFUSED(write(d / "intx.ply",
                       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty int x\n"
                       "property float y\nproperty float z\nend_header\n" +
                           le32(1) + f32(0) + f32(0)),
                 "property 'x' of element 'vertex' must be float or double");
  EXPECT_REFUSED(write(d / "faces-first.ply",
                       "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
                       "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n"),
                 "element 'face' comes before element 'vertex'");
  std::string comment = ply_binary_triangle(false, 0, 1, 2);
  comment.insert(comment.find("end_header"), "comment just before the data\n");
  EXPECT_REFUSED(write(d / "comment.ply", comment), "end_header must directly follow an element or property line");

  // Fine: extra scalar properties, colours, an element after the faces with a list, CRLF lines.
  std::string rich =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment made here\r\nelement vertex 3\r\nproperty double x\r\n"
      "property double y\r\nproperty double z\r\nproperty uchar red\r\nproperty float quality\r\n"
      "element face 1\r\nproperty list uint8 uint32 vertex_index\r\nproperty uchar green\r\n"
      "element edge 1\r\nproperty list uchar int vertex\r\nend_header\r\n";
  const auto be64 = [](double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    return be32(std::uint32_t(u >> 32)) + be32(std::uint32_t(u));
  };
  for (int k = 0; k < 3; ++k)
    rich += be64(k == 1) + be64(k == 2) + be64(0) + '\x7f' + f32(0.5f, true);  // x y z red quality
  rich += std::string("\3") + be32(0) + be32(1) + be32(2) + '\x10';
  rich += std::string("\2") + be32(0) + be32(1);
  EXPECT_EQ(read_model(write(d / "rich.ply", rich).string()).elements.at(0).triangle_count(), 1u);
}

TEST(ReadHostileOff, CountsIndicesAndHeaders) {
  const fs::path d = dir();
  EXPECT_REFUSED(write(d / "billion.off", "OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "1000000000 vertices, more than the limit of 100000000");
  EXPECT_REFUSED(write(d / "many.off", "OFF\n5000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "bytes after the counts can hold");
  EXPECT_REFUSED(write(d / "comment.off", "OFF\n# made by hand\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "expected the counts 'vertices faces edges', got '#'");
  EXPECT_REFUSED(write(d / "two.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "three counts");
  EXPECT_REFUSED(write(d / "negative.off", "OFF\n-3 1 0\n"), "expected the counts");
  EXPECT_REFUSED(write(d / "inline.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "must stand alone");
  EXPECT_REFUSED(write(d / "binary.off", "OFF BINARY\n"), "binary OFF is not read");
  EXPECT_REFUSED(write(d / "4d.off", "4OFF\n"), "other than 3 dimensions");
  EXPECT_REFUSED(write(d / "plain.off", "PLY\n"), "not an OFF file");
  EXPECT_REFUSED(write(d / "index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                 "face 0 uses vertex 7, but the file has 3 vertices");
  EXPECT_REFUSED(write(d / "negidx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -2 1\n"), "negative vertex index -2");
  EXPECT_REFUSED(write(d / "size.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n"), "the vertex count '-1'");
  EXPECT_REFUSED(write(d / "huge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"),
                 "the file ends in face 0");
  EXPECT_REFUSED(write(d / "colour.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n"), "need a COFF header");
  EXPECT_REFUSED(write(d / "extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"),
                 "data after the last of the 1 faces");
  EXPECT_REFUSED(write(d / "coord.off", "OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n"),
                 "vertex 1: 'x' is not a finite number");
  EXPECT_REFUSED(write(d / "short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n" + std::string(10, ' ')),
                 "the file ends in vertex 2 of 3");

  // Fine: COFF with colours, comments of a sort OpenMesh reads as the rest of a vertex line.
  const Model m = read_model(
      write(d / "good.off",
            "COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0\n0 1 0 0 0 255\n1 1 0 1 1 1\n3 0 1 2 1 0 0\n3 1 3 2\n")
          .string());
  EXPECT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.elements[0].triangle_count(), 2u);
}
