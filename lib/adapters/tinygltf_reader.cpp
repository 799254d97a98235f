// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 / GLB reading for mesh/read.h. TINYGLTF_IMPLEMENTATION lives in
// tinygltf_writer.cpp; the defines here must match it. nlohmann/json comes
// first, as there.
//
// The file is read and checked here before tinygltf sees it: the GLB layout,
// the JSON nesting, every buffer's URI (resolved and approved here) and every
// buffer view's range. tinygltf then parses the bytes with file callbacks
// that open only the approved buffer files, so it never opens a path of its
// own. The node hierarchy is walked without recursion, and what it expands
// to is counted before anything is expanded.
#include <nlohmann/json.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/output.h"
#include "io/json.h"
#include "mesh/formats.h"

namespace gf::mesh::detail {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Mat4 = std::array<double, 16>;  // column-major, as glTF

constexpr std::uint64_t saturated = std::numeric_limits<std::uint64_t>::max();

std::uint64_t add_sat(std::uint64_t a, std::uint64_t b) { return a > saturated - b ? saturated : a + b; }
std::string count_text(std::uint64_t n) {
  return n == saturated ? "more than " + std::to_string(saturated) : std::to_string(n);
}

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
  const double tx = n.translation.size() == 3 ? n.translation[0] : 0,
               ty = n.translation.size() == 3 ? n.translation[1] : 0,
               tz = n.translation.size() == 3 ? n.translation[2] : 0;
  double x = 0, y = 0, z = 0, w = 1;
  if (n.rotation.size() == 4) x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
  const double sx = n.scale.size() == 3 ? n.scale[0] : 1, sy = n.scale.size() == 3 ? n.scale[1] : 1,
               sz = n.scale.size() == 3 ? n.scale[2] : 1;
  const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - z * w), r02 = 2 * (x * z + y * w);
  const double r10 = 2 * (x * y + z * w), r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - x * w);
  const double r20 = 2 * (x * z - y * w), r21 = 2 * (y * z + x * w), r22 = 1 - 2 * (x * x + y * y);
  return {r00 * sx, r10 * sx, r20 * sx, 0, r01 * sy, r11 * sy, r21 * sy, 0,
          r02 * sz, r12 * sz, r22 * sz, 0, tx,       ty,       tz,       1};
}

// ---- The file: GLB layout --------------------------------------------------

std::uint32_t le32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t(u[0]) | std::uint32_t(u[1]) << 8 | std::uint32_t(u[2]) << 16 | std::uint32_t(u[3]) << 24;
}

struct Glb {
  std::string_view json;
  std::uint64_t bin_size = 0;  // 0: no BIN chunk
};

// glTF 2.0 §4.4: a 12-byte header (magic, version 2, length = the file's
// size), a JSON chunk, then optionally a BIN chunk and chunks to ignore, each
// chunk an 8-byte header (length, type) and its data.
Glb check_glb(std::string_view b, const std::string& where) {
  if (b.size() < 20)
    throw InputError(where,
                     "GLB: " + std::to_string(b.size()) + " bytes, shorter than its 12-byte header and a chunk header");
  if (b.substr(0, 4) != "glTF") throw InputError(where, "GLB: not a binary glTF file (the magic is not 'glTF')");
  if (const std::uint32_t version = le32(b.data() + 4); version != 2)
    throw InputError(where, "GLB: version " + std::to_string(version) + " is not read (expected 2)");
  if (const std::uint32_t length = le32(b.data() + 8); length != b.size())
    throw InputError(where, "GLB: the header's length " + std::to_string(length) + " is not the file's size " +
                                std::to_string(b.size()));
  Glb glb;
  std::uint64_t at = 12;
  for (int chunk = 0; at < b.size(); ++chunk) {
    if (b.size() - at < 8)
      throw InputError(
          where, "GLB: " + std::to_string(b.size() - at) + " stray bytes after chunk " + std::to_string(chunk - 1));
    const std::uint64_t length = le32(b.data() + at), type = le32(b.data() + at + 4);
    if (length > b.size() - at - 8)
      throw InputError(where, "GLB: chunk " + std::to_string(chunk) + " claims " + std::to_string(length) +
                                  " bytes, but only " + std::to_string(b.size() - at - 8) + " follow its header");
    if (chunk == 0) {
      if (type != 0x4E4F534A) throw InputError(where, "GLB: the first chunk is not JSON");
      if (length == 0) throw InputError(where, "GLB: the JSON chunk is empty");
      glb.json = b.substr(at + 8, length);
    } else if (chunk == 1) {
      if (type != 0x004E4942) throw InputError(where, "GLB: the second chunk is not BIN");
      if (length < 4 || length % 4 != 0)
        throw InputError(where,
                         "GLB: the BIN chunk's length " + std::to_string(length) + " is not a positive multiple of 4");
      glb.bin_size = length;
    }
    at += 8 + length;
  }
  return glb;
}

// ---- The JSON: how much of it ------------------------------------------------

// Counts the values of a JSON text (a SAX pass: nothing is built) and stops
// past `limit`.
struct ValueCounter : nlohmann::json_sax<Json> {
  std::uint64_t values = 0, limit = 0;
  bool one() { return ++values <= limit; }
  bool null() override { return one(); }
  bool boolean(bool) override { return one(); }
  bool number_integer(number_integer_t) override { return one(); }
  bool number_unsigned(number_unsigned_t) override { return one(); }
  bool number_float(number_float_t, const string_t&) override { return one(); }
  bool string(string_t&) override { return one(); }
  bool binary(binary_t&) override { return one(); }
  bool start_object(std::size_t) override { return one(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return one(); }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

// ---- Buffer URIs -------------------------------------------------------------

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// RFC 3986 percent-decoding ("%2e%2e%2f" is "../"); nullopt for a malformed
// escape or a decoded NUL.
std::optional<std::string> percent_decode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    if (i + 2 >= s.size()) return std::nullopt;
    const int hi = hex_digit(s[i + 1]), lo = hex_digit(s[i + 2]);
    if (hi < 0 || lo < 0 || (hi == 0 && lo == 0)) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (out.find('\0') != std::string::npos) return std::nullopt;
  return out;
}

// The path tinygltf asks its file callbacks for: its own decoding (which
// also turns '+' into a space) joined to the base folder, as in
// tinygltf::LoadExternalFile. Only used as the key of an approved file.
std::string tinygltf_request(const std::string& base, const std::string& uri) {
  std::string decoded;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      decoded += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      const int hi = std::max(hex_digit(uri[i + 1]), 0), lo = std::max(hex_digit(uri[i + 2]), 0);
      decoded += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      decoded += uri[i];
    }
  }
  if (base.empty()) return decoded;
  return base.back() == '/' ? base + decoded : base + "/" + decoded;
}

// The data: URIs tinygltf decodes (tinygltf::IsDataURI): base64 only.
constexpr const char* data_uri_prefixes[] = {"data:application/octet-stream;base64,",
                                             "data:application/gltf-buffer;base64,",
                                             "data:image/jpeg;base64,",
                                             "data:image/png;base64,",
                                             "data:image/bmp;base64,",
                                             "data:image/gif;base64,",
                                             "data:text/plain;base64,"};

// An RFC 3986 scheme ("http", "file", "data"), lower case, or empty.
std::string uri_scheme(std::string_view uri) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos || colon == 0) return {};
  const auto cut = uri.find_first_of("/?#");
  if (cut != std::string_view::npos && cut < colon) return {};
  std::string scheme;
  for (std::size_t i = 0; i < colon; ++i) {
    const char c = uri[i];
    const bool ok = std::isalpha(static_cast<unsigned char>(c)) ||
                    (i > 0 && (std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.'));
    if (!ok) return {};
    scheme += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return scheme;
}

bool inside(const fs::path& p, const fs::path& folder) {
  auto f = folder.begin(), q = p.begin();
  for (; f != folder.end(); ++f, ++q) {
    if (f->empty()) continue;  // a trailing separator
    if (q == p.end() || *q != *f) return false;
  }
  return true;
}

// What tinygltf may read: the path it will ask for -> the file approved.
struct Approved {
  std::map<std::string, std::string> files;
};

bool fs_exists(const std::string& path, void* user) { return static_cast<Approved*>(user)->files.count(path) > 0; }

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto& files = static_cast<Approved*>(user)->files;
  const auto it = files.find(path);
  if (it == files.end()) {
    if (err) *err += "not a file this reader approved";
    return false;
  }
  try {
    const std::string bytes = read_file(it->second);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err += e.what();
    return false;
  }
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed here";
  return false;
}

std::optional<std::uint64_t> unsigned_of(const Json& o, const char* key) {
  const auto it = o.find(key);
  if (it == o.end()) return std::nullopt;
  if (it->is_number_unsigned()) return it->get<std::uint64_t>();
  if (it->is_number_integer() && it->get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(it->get<std::int64_t>());
  return std::nullopt;
}

struct UriCheck {
  const std::string& where;
  const ReadOptions& options;
  fs::path folder;   // canonical folder of the model
  std::string base;  // what tinygltf is given as its base folder
  Approved approved;

  [[noreturn]] void refuse(std::size_t i, const std::string& uri, const std::string& why) const {
    // The URI as a message can show it: 200 characters at most, controls as '?'.
    std::string shown = uri.substr(0, 200) + (uri.size() > 200 ? "..." : "");
    for (char& c : shown)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    throw InputError(where, "buffer " + std::to_string(i) + ": uri '" + shown + "' " + why);
  }

  // Approves the file of one external buffer URI.
  void approve(std::size_t i, const std::string& uri, std::uint64_t byte_length) {
    const std::string allow = " (--allow-external-uris to allow)";
    const std::string scheme = uri_scheme(uri);
    std::string rest = uri;
    if (scheme == "file") {
      if (!options.allow_external_uris)
        refuse(i, uri, "is a file: URI, which points outside the model's folder" + allow);
      rest = uri.substr(5);
      if (rest.rfind("//", 0) == 0) {  // file://host/path: only an empty host or localhost is local
        const auto slash = rest.find('/', 2);
        const std::string host = rest.substr(2, slash == std::string::npos ? std::string::npos : slash - 2);
        if (!host.empty() && host != "localhost")
          refuse(i, uri, "names the host '" + host + "'; only local files are read");
        rest = slash == std::string::npos ? std::string() : rest.substr(slash);
      }
    } else if (!scheme.empty()) {
      refuse(i, uri, "has the scheme '" + scheme + ":'; only data: URIs and relative paths are read");
    }
    const std::optional<std::string> decoded = percent_decode(rest);
    if (!decoded) refuse(i, uri, "has a malformed percent-encoding (or an encoded NUL)");
    if (decoded->empty()) refuse(i, uri, "is empty");
    const fs::path target(*decoded);
    if (target.is_absolute() && !options.allow_external_uris)
      refuse(i, uri, "is an absolute path, which points outside the model's folder" + allow);
    std::error_code ec;
    const fs::path resolved = fs::weakly_canonical(target.is_absolute() ? target : folder / target, ec);
    if (ec) refuse(i, uri, "cannot be resolved: " + ec.message());
    if (!options.allow_external_uris && !inside(resolved, folder))
      refuse(i, uri, "points outside the model's folder" + allow);
    std::uint64_t size = 0;
    try {
      size = check_input_file(resolved.string());
    } catch (const InputError& e) {
      refuse(i, uri, "(" + e.where() + "): " + e.what());
    }
    if (size != byte_length)
      refuse(i, uri,
             "has " + std::to_string(size) + " bytes, but the buffer's byteLength is " + std::to_string(byte_length));
    const std::string key = tinygltf_request(base, uri);
    const auto [it, fresh] = approved.files.emplace(key, resolved.string());
    if (!fresh && it->second != resolved.string()) refuse(i, uri, "is ambiguous beside another buffer's uri");
  }

  // The decoded size of a data: URI tinygltf will decode, checked as its
  // tinygltf::base64_decode reads it: the base64 characters, then at most two
  // '='. That decoder counts in an int: the limit keeps the text well below
  // 2^31.
  std::uint64_t data_uri_size(const std::string& what, const std::string& uri) const {
    const char* const* prefix = std::find_if(std::begin(data_uri_prefixes), std::end(data_uri_prefixes),
                                             [&](const char* p) { return uri.rfind(p, 0) == 0; });
    if (prefix == std::end(data_uri_prefixes))
      throw InputError(where, what +
                                  ": a data: URI other than base64 application/octet-stream, "
                                  "application/gltf-buffer, image/jpeg, png, bmp, gif or text/plain");
    const std::string_view text = std::string_view(uri).substr(std::strlen(*prefix));
    std::size_t n = 0;
    while (n < text.size() && (std::isalnum(static_cast<unsigned char>(text[n])) || text[n] == '+' || text[n] == '/'))
      ++n;
    if (text.size() - n > 2 || text.find_first_not_of('=', n) != std::string_view::npos)
      throw InputError(where, what + ": data: URI is not base64 after character " + std::to_string(n));
    const std::uint64_t decoded = n / 4 * 3 + (n % 4 > 1 ? n % 4 - 1 : 0);
    if (decoded > options.max_data_uri_bytes)
      throw InputError(where, what + ": data: URI of " + std::to_string(decoded) + " bytes, more than the limit of " +
                                  std::to_string(options.max_data_uri_bytes));
    return decoded;
  }

  // Every buffer, buffer view and image of the document. Images are never
  // read from files (TINYGLTF_NO_EXTERNAL_IMAGE), but tinygltf decodes their
  // data: URIs: those are held to the buffers' rules.
  void check(const Json& doc, bool glb, std::uint64_t bin_size) {
    if (!doc.is_object()) return;  // tinygltf says what is wrong
    std::vector<std::uint64_t> buffer_length;
    if (const auto it = doc.find("buffers"); it != doc.end() && it->is_array()) {
      for (std::size_t i = 0; i < it->size(); ++i) {
        const Json& b = (*it)[i];
        if (!b.is_object()) throw InputError(where, "buffer " + std::to_string(i) + " is not an object");
        const std::optional<std::uint64_t> length = unsigned_of(b, "byteLength");
        if (!length)
          throw InputError(where, "buffer " + std::to_string(i) + ": byteLength is not a non-negative integer");
        buffer_length.push_back(*length);
        const auto u = b.find("uri");
        if (u == b.end()) {
          if (!glb || i != 0)
            throw InputError(where, "buffer " + std::to_string(i) +
                                        " has no uri (only the first buffer of a .glb refers to its BIN chunk)");
          if (*length > bin_size)
            throw InputError(where, "buffer 0: byteLength " + std::to_string(*length) +
                                        " is more than the BIN chunk's " + std::to_string(bin_size) + " bytes");
          continue;
        }
        if (!u->is_string()) throw InputError(where, "buffer " + std::to_string(i) + ": uri is not a string");
        const std::string& uri = u->get_ref<const std::string&>();
        if (uri_scheme(uri) == "data") {
          const std::uint64_t decoded = data_uri_size("buffer " + std::to_string(i), uri);
          if (decoded != *length)
            throw InputError(where, "buffer " + std::to_string(i) + ": data: URI holds " + std::to_string(decoded) +
                                        " bytes, but the buffer's byteLength is " + std::to_string(*length));
          continue;
        }
        approve(i, uri, *length);
      }
    }
    if (const auto it = doc.find("images"); it != doc.end() && it->is_array())
      for (std::size_t i = 0; i < it->size(); ++i) {
        const Json& image = (*it)[i];
        if (!image.is_object()) continue;  // tinygltf says what is wrong
        const auto u = image.find("uri");
        if (u != image.end() && u->is_string() && uri_scheme(u->get_ref<const std::string&>()) == "data")
          data_uri_size("image " + std::to_string(i), u->get_ref<const std::string&>());
      }
    if (const auto it = doc.find("bufferViews"); it != doc.end() && it->is_array()) {
      for (std::size_t i = 0; i < it->size(); ++i) {
        const Json& v = (*it)[i];
        const std::string name = "bufferView " + std::to_string(i);
        if (!v.is_object()) throw InputError(where, name + " is not an object");
        const std::optional<std::uint64_t> buffer = unsigned_of(v, "buffer"), length = unsigned_of(v, "byteLength");
        const std::optional<std::uint64_t> offset =
            v.contains("byteOffset") ? unsigned_of(v, "byteOffset") : std::optional<std::uint64_t>{0};
        if (!buffer || *buffer >= buffer_length.size()) throw InputError(where, name + ": no valid buffer");
        if (!length || !offset)
          throw InputError(where, name + ": byteOffset or byteLength is not a non-negative integer");
        const std::uint64_t have = buffer_length[*buffer];
        if (*length > have || *offset > have - *length)
          throw InputError(where, name + ": bytes " + std::to_string(*offset) + " + " + std::to_string(*length) +
                                      " run past buffer " + std::to_string(*buffer) + " (" + std::to_string(have) +
                                      " bytes)");
      }
    }
  }
};

// ---- Accessors ---------------------------------------------------------------

// Where accessor `index` starts, its stride; InputError unless all its
// `count` elements of `element_size` bytes lie inside its buffer view and
// the view inside its buffer (overflow-safe).
const unsigned char* accessor_data(const tinygltf::Model& m, int index, std::size_t element_size, std::size_t& stride,
                                   const std::string& where) {
  const std::string name = "accessor " + std::to_string(index);
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) throw InputError(where, name + " does not exist");
  const tinygltf::Accessor& a = m.accessors[index];
  if (a.sparse.isSparse) throw InputError(where, name + ": sparse accessors are not supported");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size()))
    throw InputError(where, name + ": no valid buffer view");
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size()))
    throw InputError(where, "bufferView " + std::to_string(a.bufferView) + ": no valid buffer");
  const auto& data = m.buffers[v.buffer].data;
  if (v.byteLength > data.size() || v.byteOffset > data.size() - v.byteLength)
    throw InputError(where, "bufferView " + std::to_string(a.bufferView) + " runs past its buffer");
  stride = v.byteStride ? v.byteStride : element_size;
  if (stride < element_size)
    throw InputError(where, name + ": byteStride " + std::to_string(stride) + " is less than its " +
                                std::to_string(element_size) + "-byte elements");
  if (a.count > 0) {
    const std::uint64_t view = v.byteLength, offset = a.byteOffset;
    // offset + stride * (count - 1) + element_size <= view, without wrapping
    if (offset > view || element_size > view - offset || (a.count - 1) > (view - offset - element_size) / stride)
      throw InputError(where, name + ": " + std::to_string(a.count) + " elements of " + std::to_string(element_size) +
                                  " bytes (stride " + std::to_string(stride) + ") from byte " + std::to_string(offset) +
                                  " run past its buffer view " + std::to_string(a.bufferView) + " (" +
                                  std::to_string(view) + " bytes)");
  }
  return data.data() + v.byteOffset + a.byteOffset;
}

bool is_triangles(const tinygltf::Primitive& p) {
  return p.mode == TINYGLTF_MODE_TRIANGLES || p.mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         p.mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

int index_size(const tinygltf::Accessor& ia) {
  return ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT     ? 4
         : ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
         : ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1
                                                                      : 0;
}

// What one instance of a node's subtree (or of a mesh) makes, saturating:
// elements (primitive instances), their vertices and triangles, skipped
// primitives, and the steps expanding it takes (`nodes`: the nodes walked
// and the empty children looked at; 0 where nothing is made, as such a
// subtree is not walked).
struct Tally {
  std::uint64_t instances = 0, nodes = 0, vertices = 0, triangles = 0, skipped = 0;
  void add(const Tally& t) {
    instances = add_sat(instances, t.instances);
    vertices = add_sat(vertices, t.vertices);
    triangles = add_sat(triangles, t.triangles);
    skipped = add_sat(skipped, t.skipped);
  }
};

struct Reader {
  const tinygltf::Model& m;
  const std::string& where;
  const ReadOptions& options;
  Model out;

  std::string node_name(int node) const {
    const std::string& n = m.nodes[node].name;
    return "node " + std::to_string(node) + (n.empty() ? "" : " ('" + n + "')");
  }

  // Checks the accessors of every primitive of `mesh` and counts them.
  Tally mesh_tally(int mesh, int node) const {
    if (mesh < 0 || mesh >= static_cast<int>(m.meshes.size()))
      throw InputError(where, node_name(node) + ": mesh " + std::to_string(mesh) + " does not exist");
    Tally t;
    for (std::size_t k = 0; k < m.meshes[mesh].primitives.size(); ++k) {
      const tinygltf::Primitive& p = m.meshes[mesh].primitives[k];
      const std::string name = "mesh " + std::to_string(mesh) + " primitive " + std::to_string(k);
      const auto pos = p.attributes.find("POSITION");
      if (!is_triangles(p) || pos == p.attributes.end()) {
        ++t.skipped;
        continue;
      }
      const auto exists = [&](int a) -> const tinygltf::Accessor& {
        if (a < 0 || a >= static_cast<int>(m.accessors.size()))
          throw InputError(where, name + ": accessor " + std::to_string(a) + " does not exist");
        return m.accessors[a];
      };
      const tinygltf::Accessor& pa = exists(pos->second);
      if (pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa.type != TINYGLTF_TYPE_VEC3)
        throw InputError(where, name + ": POSITION (accessor " + std::to_string(pos->second) + ") must be float VEC3");
      std::size_t stride = 0;
      accessor_data(m, pos->second, 12, stride, where);
      std::uint64_t n = pa.count;
      t.vertices = add_sat(t.vertices, n);
      if (p.indices >= 0) {
        const tinygltf::Accessor& ia = exists(p.indices);
        const int size = index_size(ia);
        if (size == 0 || ia.type != TINYGLTF_TYPE_SCALAR)
          throw InputError(where, name + ": indices (accessor " + std::to_string(p.indices) +
                                      ") must be unsigned byte, short or int SCALAR");
        accessor_data(m, p.indices, size, stride, where);
        n = ia.count;
      }
      t.triangles = add_sat(t.triangles, p.mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : n >= 3 ? n - 2 : 0);
      ++t.instances;
    }
    return t;
  }

  // Checks the hierarchy under `roots` (node and mesh indices, accessors,
  // cycles) without recursion and counts what expanding it makes, before
  // anything is expanded: every node's subtree, once per node (a DAG is
  // counted, not expanded).
  std::vector<Tally> count(const std::vector<int>& roots) const {
    const std::size_t n = m.nodes.size();
    std::vector<char> state(n, 0);  // 0 not seen, 1 on the path, 2 done
    std::vector<Tally> tally(n);
    std::vector<std::optional<Tally>> meshes(m.meshes.size());
    struct Frame {
      int node;
      std::size_t next;
    };
    std::vector<Frame> stack;
    for (const int root : roots) {
      if (state[root] != 0) continue;
      state[root] = 1;
      stack.push_back({root, 0});
      while (!stack.empty()) {
        Frame& f = stack.back();
        const tinygltf::Node& node = m.nodes[f.node];
        if (f.next < node.children.size()) {
          const int c = node.children[f.next++];
          if (c < 0 || c >= static_cast<int>(n))
            throw InputError(where, node_name(f.node) + ": child " + std::to_string(c) + " does not exist");
          if (state[c] == 1) throw InputError(where, "node hierarchy has a cycle at " + node_name(c));
          if (state[c] == 0) {
            state[c] = 1;
            stack.push_back({c, 0});
          }
          continue;
        }
        Tally t;
        if (node.mesh >= 0) {
          if (node.mesh >= static_cast<int>(meshes.size())) mesh_tally(node.mesh, f.node);  // throws
          if (!meshes[node.mesh]) meshes[node.mesh] = mesh_tally(node.mesh, f.node);
          t = *meshes[node.mesh];
        }
        std::uint64_t steps = 1;
        for (const int c : node.children) {
          t.add(tally[c]);
          steps = add_sat(steps, tally[c].instances > 0 ? tally[c].nodes : 1);
        }
        t.nodes = t.instances > 0 ? steps : 0;
        tally[f.node] = t;
        state[f.node] = 2;
        stack.pop_back();
      }
    }
    return tally;
  }

  void check_limits(const Tally& total) const {
    const auto over = [&](std::uint64_t have, std::uint64_t limit, const char* what, const std::string& flag = "") {
      if (have > limit)
        throw InputError(where, "the node hierarchy expands to " + count_text(have) + " " + what +
                                    ", more than the limit of " + std::to_string(limit) +
                                    (flag.empty() ? std::string() : " (" + flag + ")"));
    };
    over(total.instances, options.max_elements, "primitive instances", options.max_elements_flag);
    over(total.nodes, options.max_node_instances, "node instances");
    over(total.vertices, options.max_vertices, "vertices");
    over(total.triangles, options.max_triangles, "triangles");
  }

  // Expands the checked hierarchy depth first, children in order, without
  // recursion.
  void expand(const std::vector<int>& roots, const std::vector<Tally>& tally) {
    struct Item {
      int node;
      Mat4 parent;
    };
    std::vector<Item> stack;
    // A subtree that makes no element is not walked; its skipped primitives
    // are counted.
    const auto push = [&](int node, const Mat4& parent) {
      if (tally[node].instances > 0)
        stack.push_back({node, parent});
      else
        out.skipped_primitives += tally[node].skipped;
    };
    for (auto r = roots.rbegin(); r != roots.rend(); ++r) push(*r, identity());
    while (!stack.empty()) {
      const Item item = stack.back();
      stack.pop_back();
      const tinygltf::Node& n = m.nodes[item.node];
      const Mat4 world = multiply(item.parent, local_matrix(n));
      if (!std::all_of(world.begin(), world.end(), [](double v) { return std::isfinite(v); }))
        throw InputError(where, node_name(item.node) + ": the transform is not finite (NaN or infinite)");
      if (n.mesh >= 0) {
        const tinygltf::Mesh& mesh = m.meshes[n.mesh];
        const std::string base = !n.name.empty()      ? n.name
                                 : !mesh.name.empty() ? mesh.name
                                                      : "node-" + std::to_string(item.node);
        // extras.label (as mesh/write.h writes it) labels every primitive of the node.
        std::string label;
        if (n.extras.IsObject() && n.extras.Has("label") && n.extras.Get("label").IsString())
          label = n.extras.Get("label").Get<std::string>();
        for (std::size_t k = 0; k < mesh.primitives.size(); ++k)
          add_primitive(mesh.primitives[k], world, mesh.primitives.size() > 1 ? base + ".p" + std::to_string(k) : base,
                        label);
      }
      for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) push(*c, world);
    }
  }

  void add_primitive(const tinygltf::Primitive& p, const Mat4& w, const std::string& name, const std::string& label) {
    const auto pos = p.attributes.find("POSITION");
    if (!is_triangles(p) || pos == p.attributes.end()) {
      ++out.skipped_primitives;
      return;
    }
    const tinygltf::Accessor& pa = m.accessors[pos->second];
    if (pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa.type != TINYGLTF_TYPE_VEC3)
      throw InputError(where, "'" + name + "': POSITION must be float VEC3");
    Element e;
    e.name = name;
    e.label = label;
    if (p.material >= 0 && p.material < static_cast<int>(m.materials.size())) e.material = m.materials[p.material].name;
    std::size_t stride = 0;
    const unsigned char* src = accessor_data(m, pos->second, 12, stride, where);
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
      const tinygltf::Accessor& ia = m.accessors[p.indices];
      const int size = index_size(ia);
      if (size == 0 || ia.type != TINYGLTF_TYPE_SCALAR)
        throw InputError(where, "'" + name + "': bad index accessor type");
      const unsigned char* is = accessor_data(m, p.indices, size, stride, where);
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
    for (std::size_t i = 0; i < idx.size(); ++i)
      if (idx[i] >= e.positions.size())
        throw InputError(where, "'" + name + "': index " + std::to_string(i) + " uses vertex " +
                                    std::to_string(idx[i]) + ", but POSITION has " +
                                    std::to_string(e.positions.size()));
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

Model read_gltf(const std::string& path, const ReadOptions& options) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool binary = ext == ".glb";
  const std::string bytes = read_file(path);
  if (bytes.size() > std::numeric_limits<std::uint32_t>::max())
    throw InputError(path, "a glTF file of " + std::to_string(bytes.size()) + " bytes is more than 4 GiB");
  Glb glb;
  if (binary)
    glb = check_glb(bytes, path);
  else
    glb.json = bytes;
  // Before tinygltf sees the JSON: its nesting (tinygltf's conversion of
  // extras recurses) and its size in values, then a plain parse for the
  // checks of buffers and views (io::parse_json's callback parser is slow on
  // long arrays of objects, such as a node list).
  io::check_json_depth(glb.json, path);
  ValueCounter counter;
  counter.limit = options.max_gltf_values;
  Json::sax_parse(glb.json.begin(), glb.json.end(), &counter);
  if (counter.values > counter.limit)
    throw InputError(path, "the glTF JSON holds more than " + std::to_string(counter.limit) + " values (the limit)");
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  const fs::path folder = ec ? fs::path() : fs::weakly_canonical(absolute.parent_path(), ec);
  if (ec) throw InputError(path, "cannot resolve the model's folder: " + ec.message());
  UriCheck uris{path, options, folder, {}, {}};
  uris.base = uris.folder.string();
  try {
    uris.check(Json::parse(glb.json.begin(), glb.json.end()), binary, glb.bin_size);
  } catch (const Json::exception& e) {
    throw InputError(path, std::string("invalid JSON: ") + e.what());
  }

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(ignore_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &uris.approved});
  tinygltf::Model m;
  std::string err, warn;
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned int>(bytes.size()), uris.base)
             : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                          uris.base);
  if (!ok) {
    if (err.size() > 500) err = err.substr(0, 500) + "...";  // tinygltf quotes whole data: URIs
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw InputError(path, "cannot read glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
  Reader r{m, path, options, {}};
  std::vector<int> roots;
  if (!m.scenes.empty()) {
    const int s = m.defaultScene >= 0 && m.defaultScene < static_cast<int>(m.scenes.size()) ? m.defaultScene : 0;
    roots = m.scenes[s].nodes;
    for (const int n : roots)
      if (n < 0 || n >= static_cast<int>(m.nodes.size()))
        throw InputError(path, "scene " + std::to_string(s) + ": node " + std::to_string(n) + " does not exist");
  } else {
    std::vector<bool> child(m.nodes.size(), false);
    for (const auto& n : m.nodes)
      for (const int c : n.children)
        if (c >= 0 && c < static_cast<int>(child.size())) child[c] = true;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  const std::vector<Tally> tally = r.count(roots);
  Tally total;
  for (const int n : roots) {
    total.add(tally[n]);
    total.nodes = add_sat(total.nodes, tally[n].nodes);
  }
  r.check_limits(total);
  r.expand(roots, tally);
  r.out.up = Up::y;
  return std::move(r.out);
}

}  // namespace gf::mesh::detail
