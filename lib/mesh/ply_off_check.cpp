// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/ply_off_check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "core/error.h"

namespace gf::mesh::detail {

namespace {

constexpr std::uint64_t max_u32 = std::numeric_limits<std::uint32_t>::max();

// std::isspace in the C locale, as std::istream skips it.
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

std::size_t line_of(std::string_view s, std::size_t pos) {
  return static_cast<std::size_t>(std::count(s.begin(), s.begin() + std::min(pos, s.size()), '\n')) + 1;
}

std::string quoted(std::string_view t) { return "'" + std::string(t.substr(0, 40)) + (t.size() > 40 ? "...'" : "'"); }

// A token `std::istream >> float` reads whole and without failing: a finite
// number within float's range (an underflow reads as 0); an optional '+'.
bool real_token(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && (std::isdigit(static_cast<unsigned char>(t[1])) || t[1] == '.'))
    t.remove_prefix(1);
  if (t.empty()) return false;
  float f = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), f);
  if (r.ptr != t.data() + t.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    double d = 0;
    const auto rd = std::from_chars(t.data(), t.data() + t.size(), d);
    return rd.ec == std::errc() && rd.ptr == t.data() + t.size() && std::abs(d) < 1;
  }
  return r.ec == std::errc() && std::isfinite(f);
}

// A decimal integer with an optional sign, or nullopt (also beyond 64 bits).
std::optional<long long> int_token(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && std::isdigit(static_cast<unsigned char>(t[1]))) t.remove_prefix(1);
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

// Whitespace-separated tokens, as std::istream >> reads them.
struct Tokens {
  std::string_view s;
  std::size_t pos = 0;
  std::size_t start = 0;  // of the last token

  std::string_view next() {
    while (pos < s.size() && is_space(s[pos])) ++pos;
    start = pos;
    while (pos < s.size() && !is_space(s[pos])) ++pos;
    return s.substr(start, pos - start);
  }
  // The rest of the current line, as std::getline skips it.
  void skip_line() {
    const auto nl = s.find('\n', pos);
    pos = nl == std::string_view::npos ? s.size() : nl + 1;
  }
  bool line_rest_blank() const {
    for (std::size_t i = pos; i < s.size() && s[i] != '\n'; ++i)
      if (!is_space(s[i])) return false;
    return true;
  }
  bool rest_blank() const {
    for (std::size_t i = pos; i < s.size(); ++i)
      if (!is_space(s[i])) return false;
    return true;
  }
  std::string line() const { return "line " + std::to_string(line_of(s, start)); }
};

// Face indices as OpenMesh's importer takes them: an index must name a
// vertex; a face with fewer than 3 vertices or a repeated one is left out
// (counted here, as OpenMesh says nothing or only prints a line).
struct Faces {
  const std::string& where;
  const ReadOptions& limits;
  MeshFileCounts& counts;
  std::string_view bytes;  // the file, for the line or byte of an error
  bool binary;
  std::vector<long long> face, sorted;

  // Index `v` of face `f`, read at byte `pos` of the file.
  void index(std::uint64_t f, long long v, std::size_t pos) {
    if (v >= 0 && static_cast<std::uint64_t>(v) < counts.vertices) {
      face.push_back(v);
      return;
    }
    const std::string at = binary ? "byte " + std::to_string(pos) : "line " + std::to_string(line_of(bytes, pos));
    if (v < 0)
      throw InputError(
          where, "face " + std::to_string(f) + " has the negative vertex index " + std::to_string(v) + " (" + at + ")");
    throw InputError(where, "face " + std::to_string(f) + " uses vertex " + std::to_string(v) + ", but the file has " +
                                std::to_string(counts.vertices) + " vertices (" + at + ")");
  }
  void end() {
    sorted = face;
    std::sort(sorted.begin(), sorted.end());
    if (face.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      ++counts.dropped;
    } else {
      counts.triangles += face.size() - 2;
      if (counts.triangles > limits.max_triangles)
        throw InputError(where,
                         "the faces make more than " + std::to_string(limits.max_triangles) + " triangles (the limit)");
    }
    face.clear();
  }
};

void check_count(const std::string& where, const std::string& at, const char* what, std::uint64_t n,
                 std::uint64_t limit) {
  if (n > limit)
    throw InputError(where,
                     at + ": " + std::to_string(n) + " " + what + ", more than the limit of " + std::to_string(limit));
}

// ---- PLY ---------------------------------------------------------------------

enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<Type> ply_type(std::string_view s) {
  if (s == "char" || s == "int8") return Type::int8;
  if (s == "uchar" || s == "uint8") return Type::uint8;
  if (s == "short" || s == "int16") return Type::int16;
  if (s == "ushort" || s == "uint16") return Type::uint16;
  if (s == "int" || s == "int32") return Type::int32;
  if (s == "uint" || s == "uint32") return Type::uint32;
  if (s == "float" || s == "float32") return Type::float32;
  if (s == "double" || s == "float64") return Type::float64;
  return std::nullopt;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::int8:
    case Type::uint8:
      return 1;
    case Type::int16:
    case Type::uint16:
      return 2;
    case Type::float64:
      return 8;
    default:
      return 4;
  }
}

bool is_real(Type t) { return t == Type::float32 || t == Type::float64; }
bool is_signed(Type t) { return t == Type::int8 || t == Type::int16 || t == Type::int32; }

// How OpenMesh's PLY reader takes a value: skipped, into a float, an int or
// an unsigned int; a face's vertex indices.
enum class Use { skip, real, integer, unsigned_int, indices };

struct Property {
  std::string name;
  Type type = Type::float32;
  bool list = false;
  Type count = Type::uint8;
  Use use = Use::skip;
  std::size_t line = 0;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::size_t line = 0;
};

struct PlyHeader {
  bool binary = false, big_endian = false;
  std::vector<PlyElement> elements;
  std::size_t data = 0;  // where the data starts
};

std::vector<std::string_view> split(std::string_view line, std::vector<std::size_t>* ends = nullptr,
                                    std::size_t offset = 0) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    out.push_back(line.substr(b, i - b));
    if (ends) ends->push_back(offset + i);
  }
  return out;
}

PlyHeader parse_ply_header(std::string_view bytes, const std::string& where) {
  PlyHeader h;
  const std::string_view prefix = bytes.substr(0, max_ply_header_bytes);  // no line is looked for beyond it
  std::size_t pos = 0, line_no = 0;
  std::size_t stream_pos = 0;  // where OpenMesh's header stream stands before it reads a keyword
  std::string_view line;
  std::size_t line_start = 0;
  const auto next_line = [&] {
    if (pos >= bytes.size()) return false;
    const auto nl = prefix.find('\n', pos);
    if (nl == std::string_view::npos && prefix.size() < bytes.size())
      throw InputError(where,
                       "PLY: no end_header line in the first " + std::to_string(max_ply_header_bytes) + " bytes");
    line_start = pos;
    const std::size_t end = nl == std::string_view::npos ? bytes.size() : nl;
    line = bytes.substr(pos, end - pos);
    pos = nl == std::string_view::npos ? bytes.size() : nl + 1;
    ++line_no;
    return true;
  };
  const auto at = [&] { return "PLY header line " + std::to_string(line_no); };
  std::vector<std::size_t> ends;
  std::vector<std::string_view> tok;
  const auto next_tokens = [&] {
    while (next_line()) {
      ends.clear();
      tok = split(line, &ends, line_start);
      if (!tok.empty()) return true;
    }
    return false;
  };
  if (!next_tokens() || line_no != 1 || tok.size() != 1 || (tok[0] != "ply" && tok[0] != "PLY"))
    throw InputError(where, "not a PLY file (the first line must be 'ply')");
  if (!next_tokens()) throw InputError(where, "PLY: the header ends after its first line");
  if (tok[0] != "format" || tok.size() != 3)
    throw InputError(where, at() + ": expected 'format ascii 1.0' (or binary_little_endian, binary_big_endian)");
  if (tok[1] == "binary_little_endian" || tok[1] == "binary_big_endian") {
    h.binary = true;
    h.big_endian = tok[1] == "binary_big_endian";
  } else if (tok[1] != "ascii") {
    throw InputError(where,
                     at() + ": format " + quoted(tok[1]) + " is not ascii, binary_little_endian or binary_big_endian");
  }
  double version = 0;
  if (!real_token(tok[2]) || std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), version).ec != std::errc() ||
      version != 1.0)
    throw InputError(where, at() + ": format version " + quoted(tok[2]) + " is not 1.0");
  stream_pos = ends.back();
  while (true) {
    if (!next_tokens()) throw InputError(where, "PLY: the header has no end_header line");
    const std::string_view key = tok[0];
    if (key == "end_header") {
      if (tok.size() != 1) throw InputError(where, at() + ": end_header must stand alone on its line");
      h.data = pos;
      if (h.binary) {
        // OpenMesh seeks back to where its stream stood before "end_header"
        // and skips 12 bytes (14 after "\r\n"): the data must start there.
        const bool crlf = stream_pos + 1 < bytes.size() && bytes[stream_pos] == '\r' && bytes[stream_pos + 1] == '\n';
        if (stream_pos + (crlf ? 14 : 12) != h.data)
          throw InputError(where, at() +
                                      ": in a binary PLY, end_header must directly follow an element or property "
                                      "line (no comment, blank line or trailing space before it; OpenMesh would "
                                      "misplace the data)");
      }
      return h;
    }
    if (key == "comment") {
      stream_pos = pos;  // OpenMesh skips the rest of the line
      continue;
    }
    if (key == "obj_info") {
      for (std::size_t i = 1; i < tok.size(); ++i)
        if (tok[i] == "element" || tok[i] == "property" || tok[i] == "comment" || tok[i] == "end_header")
          throw InputError(where,
                           at() + ": obj_info holds the keyword " + quoted(tok[i]) + ", which OpenMesh would read");
      stream_pos = ends.back();
      continue;
    }
    stream_pos = ends.back();
    if (key == "element") {
      if (tok.size() != 3) throw InputError(where, at() + ": expected 'element NAME COUNT'");
      const std::optional<long long> n = int_token(tok[2]);
      if (!n || *n < 0 || tok[2][0] == '+' || tok[2][0] == '-' || static_cast<std::uint64_t>(*n) > max_u32)
        throw InputError(where, at() + ": element count " + quoted(tok[2]) + " is not an integer from 0 to " +
                                    std::to_string(max_u32));
      for (const PlyElement& e : h.elements)
        if (e.name == tok[1]) throw InputError(where, at() + ": a second element " + quoted(tok[1]));
      h.elements.push_back({std::string(tok[1]), static_cast<std::uint64_t>(*n), {}, line_no});
      continue;
    }
    if (key == "property") {
      if (h.elements.empty()) throw InputError(where, at() + ": a property before any element");
      Property p;
      p.line = line_no;
      if (tok.size() == 5 && tok[1] == "list") {
        const std::optional<Type> count = ply_type(tok[2]), entry = ply_type(tok[3]);
        // OpenMesh reads list counts of these types only.
        if (tok[2] != "uchar" && tok[2] != "uint8" && tok[2] != "uint16" && tok[2] != "int")
          throw InputError(where,
                           at() + ": list count type " + quoted(tok[2]) + " is not read (uchar, uint8, uint16 or int)");
        if (!entry) throw InputError(where, at() + ": unknown list entry type " + quoted(tok[3]));
        p.list = true;
        p.count = *count;
        p.type = *entry;
        p.name = tok[4];
      } else if (tok.size() == 3 && tok[1] != "list") {
        // OpenMesh takes "property NAME TYPE" too.
        const std::optional<Type> a = ply_type(tok[1]), b = ply_type(tok[2]);
        if (!a && !b) throw InputError(where, at() + ": unknown property type " + quoted(tok[1]));
        p.type = a ? *a : *b;
        p.name = a ? tok[2] : tok[1];
      } else {
        throw InputError(where, at() + ": expected 'property TYPE NAME' or 'property list COUNT TYPE NAME'");
      }
      for (const Property& q : h.elements.back().props)
        if (q.name == p.name)
          throw InputError(
              where, at() + ": a second property " + quoted(p.name) + " in element " + quoted(h.elements.back().name));
      h.elements.back().props.push_back(p);
      continue;
    }
    throw InputError(where, at() + ": unknown header keyword " + quoted(key));
  }
}

// Decides how OpenMesh reads every property, refusing what it would misread.
void check_ply_layout(PlyHeader& h, const std::string& where, const ReadOptions& limits) {
  std::size_t vertex = h.elements.size(), face = h.elements.size();
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex") vertex = i;
    if (h.elements[i].name == "face") face = i;
  }
  const auto at = [](std::size_t line) { return "PLY header line " + std::to_string(line); };
  if (face < h.elements.size() && vertex < h.elements.size() && face < vertex)
    throw InputError(where, at(h.elements[face].line) + ": element 'face' comes before element 'vertex'");
  // OpenMesh reads the elements up to the face element and stops there.
  const std::size_t last = face < h.elements.size() ? face : h.elements.size() - 1;
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    PlyElement& e = h.elements[i];
    const bool is_vertex = i == vertex, is_face = i == face;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      Property& p = e.props[k];
      const std::string& n = p.name;
      const std::string what = "property " + quoted(n) + " of element " + quoted(e.name);
      if (p.list) {
        if (is_face && (n == "vertex_indices" || n == "vertex_index")) {
          if (k != 0) throw InputError(where, at(p.line) + ": " + what + " must be the element's first property");
          if (is_real(p.type)) throw InputError(where, at(p.line) + ": " + what + " must hold integers");
          p.use = Use::indices;
        } else if (!(is_face && n == "texcoord") && i <= last) {
          throw InputError(where, at(p.line) + ": OpenMesh does not read list " + what +
                                      " (only the face's vertex_indices and texcoord)");
        }
        continue;
      }
      const bool colour = n == "red" || n == "green" || n == "blue" || n == "alpha" ||
                          (is_vertex && (n == "diffuse_red" || n == "diffuse_green" || n == "diffuse_blue"));
      const bool vector = is_vertex && (n == "x" || n == "y" || n == "z" || n == "nx" || n == "ny" || n == "nz" ||
                                        n == "u" || n == "v" || n == "s" || n == "t");
      if (vector) {
        if (h.binary && !is_real(p.type))
          throw InputError(where, at(p.line) + ": " + what + " must be float or double in a binary PLY");
        p.use = Use::real;
      } else if (colour && (is_vertex || is_face)) {
        p.use = is_real(p.type) ? Use::real : Use::integer;
      } else if (is_face && n == "texnumber") {
        if (h.binary && is_real(p.type)) throw InputError(where, at(p.line) + ": " + what + " must be an integer type");
        p.use = Use::unsigned_int;
      }
    }
    if (is_vertex)
      for (const char* c : {"x", "y", "z"})
        if (std::none_of(e.props.begin(), e.props.end(), [&](const Property& p) { return p.name == c; }))
          throw InputError(where, at(e.line) + ": element 'vertex' has no property '" + c + "'");
    if (is_face && e.count > 0 && (e.props.empty() || e.props[0].use != Use::indices))
      throw InputError(where, at(e.line) + ": element 'face' has no list property vertex_indices first");
  }
  if (vertex < h.elements.size())
    check_count(where, at(h.elements[vertex].line), "vertices", h.elements[vertex].count, limits.max_vertices);
  if (face < h.elements.size())
    check_count(where, at(h.elements[face].line), "faces", h.elements[face].count, limits.max_triangles);
}

std::uint64_t read_raw(const char* p, std::size_t size, bool big) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const auto byte = static_cast<unsigned char>(p[big ? i : size - 1 - i]);
    v = v << 8 | byte;
  }
  return v;
}

long long read_int(const char* p, Type t, bool big) {
  const std::size_t size = type_size(t);
  const std::uint64_t raw = read_raw(p, size, big);
  if (!is_signed(t)) return static_cast<long long>(raw);
  const std::uint64_t sign = std::uint64_t{1} << (8 * size - 1);
  return static_cast<long long>(raw ^ sign) - static_cast<long long>(sign);
}

}  // namespace

MeshFileCounts check_ply(std::string_view bytes, const std::string& where, const ReadOptions& limits) {
  PlyHeader h = parse_ply_header(bytes, where);
  check_ply_layout(h, where, limits);
  MeshFileCounts counts;
  for (const PlyElement& e : h.elements) {
    if (e.name == "vertex") counts.vertices = e.count;
    if (e.name == "face") counts.faces = e.count;
  }
  // The counts against the file's size, before anything is read: every row
  // takes at least its scalars and list counts (binary), or two bytes per
  // value (ascii: a character and a separator).
  const std::uint64_t have = bytes.size() - h.data;
  std::uint64_t need = 0;
  for (const PlyElement& e : h.elements) {
    std::uint64_t row = 0;
    for (const Property& p : e.props) row += h.binary ? type_size(p.list ? p.count : p.type) : 2;
    need += e.count * row;  // counts < 2^32, rows < 2^16 bytes
    if (need > have + (h.binary ? 0 : 1))
      throw InputError(where, "PLY: element " + quoted(e.name) + " declares " + std::to_string(e.count) +
                                  " rows, more than the " + std::to_string(have) + " bytes after the header can hold");
  }
  Faces faces{where, limits, counts, bytes, h.binary, {}, {}};
  if (h.binary) {
    std::uint64_t pos = h.data;
    for (const PlyElement& e : h.elements) {
      for (std::uint64_t r = 0; r < e.count; ++r) {
        const auto ends = [&] {
          return InputError(where, "PLY: the file ends in element " + quoted(e.name) + ", row " + std::to_string(r) +
                                       " of " + std::to_string(e.count));
        };
        for (const Property& p : e.props) {
          if (!p.list) {
            if (bytes.size() - pos < type_size(p.type)) throw ends();
            pos += type_size(p.type);
            continue;
          }
          if (bytes.size() - pos < type_size(p.count)) throw ends();
          const long long n = read_int(bytes.data() + pos, p.count, h.big_endian);
          pos += type_size(p.count);
          if (n < 0)
            throw InputError(where, "PLY: element " + quoted(e.name) + ", row " + std::to_string(r) + ": list " +
                                        quoted(p.name) + " has the negative length " + std::to_string(n));
          const std::uint64_t size = type_size(p.type);
          if (static_cast<std::uint64_t>(n) > (bytes.size() - pos) / size)
            throw InputError(where, "PLY: element " + quoted(e.name) + ", row " + std::to_string(r) + ": list " +
                                        quoted(p.name) + " of " + std::to_string(n) +
                                        " values runs past the end of the file");
          if (p.use == Use::indices) {
            for (long long k = 0; k < n; ++k)
              faces.index(r, read_int(bytes.data() + pos + k * size, p.type, h.big_endian), pos + k * size);
            faces.end();
          }
          pos += n * size;
        }
      }
    }
    if (pos != bytes.size())
      throw InputError(where, "PLY: " + std::to_string(bytes.size() - pos) + " bytes after the last element");
    return counts;
  }
  Tokens in{bytes, h.data, h.data};
  for (const PlyElement& e : h.elements) {
    for (std::uint64_t r = 0; r < e.count; ++r) {
      const auto value = [&] {
        const std::string_view t = in.next();
        if (t.empty())
          throw InputError(where, "PLY: the file ends in element " + quoted(e.name) + ", row " + std::to_string(r) +
                                      " of " + std::to_string(e.count));
        return t;
      };
      const auto bad = [&](const Property& p, std::string_view t, const char* expected) {
        return InputError(where, "PLY: element " + quoted(e.name) + ", row " + std::to_string(r) + ": " +
                                     quoted(p.name) + " is " + quoted(t) + ", not " + expected + " (" + in.line() +
                                     ")");
      };
      for (const Property& p : e.props) {
        if (!p.list) {
          const std::string_view t = value();
          if (p.use == Use::real && !real_token(t)) throw bad(p, t, "a finite number within float's range");
          if (p.use == Use::integer || p.use == Use::unsigned_int) {
            const std::optional<long long> v = int_token(t);
            const bool ok = p.use == Use::integer ? v && *v >= std::numeric_limits<std::int32_t>::min() &&
                                                        *v <= std::numeric_limits<std::int32_t>::max()
                                                  : v && *v >= 0 && static_cast<std::uint64_t>(*v) <= max_u32;
            if (!ok) throw bad(p, t, "an integer in range");
          }
          continue;
        }
        const std::string_view t = value();
        const std::optional<long long> n = int_token(t);
        if (!n || *n < 0 || static_cast<std::uint64_t>(*n) > max_u32) throw bad(p, t, "a list length");
        for (long long k = 0; k < *n; ++k) {
          const std::string_view v = value();
          if (p.use != Use::indices) continue;
          const std::optional<long long> idx = int_token(v);
          if (!idx || *idx > static_cast<long long>(max_u32)) throw bad(p, v, "a vertex index");
          faces.index(r, *idx, in.start);
        }
        if (p.use == Use::indices) faces.end();
      }
    }
  }
  if (!in.rest_blank()) {
    in.next();
    throw InputError(where, "PLY: data after the last element (" + in.line() + ")");
  }
  return counts;
}

MeshFileCounts check_off(std::string_view bytes, const std::string& where, const ReadOptions& limits) {
  // The header: [ST][C][N]OFF alone on the first line (OpenMesh reads the
  // first line whole, then the counts as tokens).
  const auto nl = bytes.find('\n');
  std::string_view head = bytes.substr(0, nl);
  while (!head.empty() && is_space(head.back())) head.remove_suffix(1);
  std::string_view kw = head;
  if (kw.rfind("ST", 0) == 0) kw.remove_prefix(2);
  const bool colours = !kw.empty() && kw[0] == 'C';
  if (colours) kw.remove_prefix(1);
  const bool normals = !kw.empty() && kw[0] == 'N';
  if (normals) kw.remove_prefix(1);
  const std::string_view dims = kw.substr(0, kw.find_first_not_of("4n"));
  if (!dims.empty() && kw.substr(dims.size()).rfind("OFF", 0) == 0)
    throw InputError(where, "OFF line 1: " + quoted(head) + " (vertices of other than 3 dimensions) is not read");
  if (kw.rfind("OFF", 0) != 0)
    throw InputError(where, "not an OFF file (the first line must be OFF, COFF, NOFF, STOFF or the like)");
  std::string_view rest = kw.substr(3);
  while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
  if (rest.rfind("BINARY", 0) == 0) throw InputError(where, "OFF line 1: binary OFF is not read");
  if (!rest.empty())
    throw InputError(where, "OFF line 1: " + quoted(head) + ": the header must stand alone on its line");
  Tokens in{bytes, nl == std::string_view::npos ? bytes.size() : nl + 1, 0};
  // The counts: three integers on one line.
  std::uint64_t n[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const std::string_view t = in.next();
    const std::optional<long long> v = int_token(t);
    if (t.empty() || !v || *v < 0 || static_cast<std::uint64_t>(*v) > max_u32)
      throw InputError(where, "OFF " + in.line() + ": expected the counts 'vertices faces edges', got " +
                                  (t.empty() ? std::string("the end of the file") : quoted(t)));
    n[k] = static_cast<std::uint64_t>(*v);
    if (k < 2 && in.line_rest_blank())
      throw InputError(where, "OFF " + in.line() + ": expected three counts 'vertices faces edges' on one line");
  }
  if (!in.line_rest_blank()) throw InputError(where, "OFF " + in.line() + ": more than three counts");
  MeshFileCounts counts;
  counts.vertices = n[0];
  counts.faces = n[1];
  check_count(where, "OFF " + in.line(), "vertices", n[0], limits.max_vertices);
  check_count(where, "OFF " + in.line(), "faces", n[1], limits.max_triangles);
  const std::uint64_t values = normals ? 6 : 3, have = bytes.size() - in.pos;
  if (n[0] * values * 2 + n[1] * 2 > have + 1)
    throw InputError(where, "OFF " + in.line() + ": " + std::to_string(n[0]) + " vertices and " + std::to_string(n[1]) +
                                " faces are more than the " + std::to_string(have) +
                                " bytes after the counts can hold");
  for (std::uint64_t v = 0; v < n[0]; ++v) {
    for (std::uint64_t k = 0; k < values; ++k) {
      const std::string_view t = in.next();
      if (t.empty())
        throw InputError(where, "OFF: the file ends in vertex " + std::to_string(v) + " of " + std::to_string(n[0]));
      if (!real_token(t))
        throw InputError(where, "OFF: vertex " + std::to_string(v) + ": " + quoted(t) +
                                    " is not a finite number within float's range (" + in.line() + ")");
    }
    in.skip_line();  // colours and texture coordinates: OpenMesh reads the rest of the line apart
  }
  Faces faces{where, limits, counts, bytes, false, {}, {}};
  for (std::uint64_t f = 0; f < n[1]; ++f) {
    const auto ends = [&] {
      return InputError(where, "OFF: the file ends in face " + std::to_string(f) + " of " + std::to_string(n[1]));
    };
    std::string_view t = in.next();
    if (t.empty()) throw ends();
    const std::optional<long long> size = int_token(t);
    if (!size || *size < 0 || static_cast<std::uint64_t>(*size) > max_u32)
      throw InputError(where, "OFF: face " + std::to_string(f) + ": the vertex count " + quoted(t) +
                                  " is not a non-negative integer (" + in.line() + ")");
    for (long long k = 0; k < *size; ++k) {
      t = in.next();
      if (t.empty()) throw ends();
      const std::optional<long long> idx = int_token(t);
      if (!idx || *idx > static_cast<long long>(max_u32))
        throw InputError(
            where, "OFF: face " + std::to_string(f) + ": " + quoted(t) + " is not a vertex index (" + in.line() + ")");
      faces.index(f, *idx, in.start);
    }
    faces.end();
    if (colours) {
      in.skip_line();  // the face's colour
    } else if (!in.line_rest_blank()) {
      in.next();
      throw InputError(where, "OFF: face " + std::to_string(f) + ": values after its vertex indices (" + in.line() +
                                  "; face colours need a COFF header)");
    }
  }
  if (!in.rest_blank()) {
    in.next();
    throw InputError(where, "OFF: data after the last of the " + std::to_string(n[1]) + " faces (" + in.line() + ")");
  }
  return counts;
}

}  // namespace gf::mesh::detail
