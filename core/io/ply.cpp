#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string_view>

#include "core/io/formats.h"
#include "core/io/number_format.h"
#include "core/io/reader_notes.h"
#include "core/io/text_scanner.h"

namespace polylab {

namespace {

enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

bool parse_type(std::string_view t, PlyType& out) {
  struct Name {
    const char* a;
    const char* b;
    PlyType type;
  };
  static const Name names[] = {
      {"char", "int8", PlyType::Int8},        {"uchar", "uint8", PlyType::Uint8},
      {"short", "int16", PlyType::Int16},     {"ushort", "uint16", PlyType::Uint16},
      {"int", "int32", PlyType::Int32},       {"uint", "uint32", PlyType::Uint32},
      {"float", "float32", PlyType::Float32}, {"double", "float64", PlyType::Float64}};
  for (const Name& n : names)
    if (t == n.a || t == n.b) {
      out = n.type;
      return true;
    }
  return false;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::Uint8:
      return 1;
    case PlyType::Int16:
    case PlyType::Uint16:
      return 2;
    case PlyType::Int32:
    case PlyType::Uint32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

bool is_integer(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::Uint8;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { Ascii, BinaryLittle, BinaryBig };

// Thrown by the value reader when the body runs out (no more lines, or not enough bytes, or a
// last line cut off half way): the reader keeps the entries read so far and says where.
struct EndOfData {};

// Reads one value of a PLY element body, in whichever encoding, as a double.
class PlyValueReader {
 public:
  PlyValueReader(ByteView bytes, size_t offset, size_t header_lines, PlyEncoding encoding)
      : encoding_(encoding),
        binary_(bytes, offset, "PLY"),
        text_(bytes, "PLY", offset, header_lines) {}

  // Moves to the next element; ASCII elements are one per line.
  void begin_element() {
    entry_start_ = binary_.offset();
    if (encoding_ != PlyEncoding::Ascii) {
      if (binary_.remaining() == 0) throw EndOfData{};
      return;
    }
    do {
      if (!text_.next_line()) throw EndOfData{};
    } while (text_.at_line_end(false));
  }

  double read(PlyType type, const char* what) {
    if (encoding_ == PlyEncoding::Ascii) {
      try {
        if (is_integer(type)) return double(text_.integer(what));
        return text_.number(what);
      } catch (const IoError&) {
        if (text_.line_is_cut()) throw EndOfData{};
        throw;
      }
    }
    if (binary_.remaining() < type_size(type)) throw EndOfData{};
    const bool big = encoding_ == PlyEncoding::BinaryBig;
    switch (type) {
      case PlyType::Int8:
        return binary_.read<int8_t>(what, big);
      case PlyType::Uint8:
        return binary_.read<uint8_t>(what, big);
      case PlyType::Int16:
        return binary_.read<int16_t>(what, big);
      case PlyType::Uint16:
        return binary_.read<uint16_t>(what, big);
      case PlyType::Int32:
        return binary_.read<int32_t>(what, big);
      case PlyType::Uint32:
        return binary_.read<uint32_t>(what, big);
      case PlyType::Float32: {
        const float v = binary_.read<float>(what, big);
        if (!std::isfinite(v)) fail_not_finite(what);
        return v;
      }
      case PlyType::Float64: {
        const double v = binary_.read<double>(what, big);
        if (!std::isfinite(v)) fail_not_finite(what);
        return v;
      }
    }
    return 0;
  }

  /// Where the current entry begins, for messages: "line N" or "byte N".
  std::string where() const {
    return ascii() ? "line " + std::to_string(text_.line_number())
                   : "byte " + std::to_string(entry_start_);
  }
  size_t offset() const { return binary_.offset(); }
  size_t remaining() const {
    return encoding_ == PlyEncoding::Ascii ? size_t(-1) : binary_.remaining();
  }
  bool ascii() const { return encoding_ == PlyEncoding::Ascii; }

 private:
  [[noreturn]] void fail_not_finite(const char* what) {
    throw IoError("PLY: " + std::string(what) + " at byte " + std::to_string(binary_.offset()) +
                  " is not a finite number");
  }

  PlyEncoding encoding_;
  BinaryCursor binary_;
  TextScanner text_;
  size_t entry_start_ = 0;
};

struct VertexLayout {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, r = -1, g = -1, b = -1, u = -1, v = -1;
  std::vector<int> scalars;  // other scalar properties
  bool color_is_integer = true;
  bool alpha = false;  // an alpha channel, which is not kept
};

// The vertex properties the reader gives a meaning, by every name in use (a null slot: alpha,
// read and dropped). One table, so that the writer can keep fields from these names.
struct StandardVertexName {
  const char* name;
  int VertexLayout::*slot;
};
constexpr StandardVertexName kStandardVertexNames[] = {
    {"x", &VertexLayout::x},
    {"y", &VertexLayout::y},
    {"z", &VertexLayout::z},
    {"nx", &VertexLayout::nx},
    {"ny", &VertexLayout::ny},
    {"nz", &VertexLayout::nz},
    {"red", &VertexLayout::r},
    {"diffuse_red", &VertexLayout::r},
    {"r", &VertexLayout::r},
    {"green", &VertexLayout::g},
    {"diffuse_green", &VertexLayout::g},
    {"g", &VertexLayout::g},
    {"blue", &VertexLayout::b},
    {"diffuse_blue", &VertexLayout::b},
    {"b", &VertexLayout::b},
    {"u", &VertexLayout::u},
    {"s", &VertexLayout::u},
    {"texture_u", &VertexLayout::u},
    {"texture_s", &VertexLayout::u},
    {"v", &VertexLayout::v},
    {"t", &VertexLayout::v},
    {"texture_v", &VertexLayout::v},
    {"texture_t", &VertexLayout::v},
    {"alpha", nullptr},
    {"diffuse_alpha", nullptr},
    {"a", nullptr},
};
// The face properties the reader gives a meaning.
constexpr const char* kStandardFaceNames[] = {"vertex_indices", "vertex_index", "texcoord"};

VertexLayout vertex_layout(const PlyElement& e) {
  VertexLayout l;
  for (int i = 0; i < int(e.properties.size()); ++i) {
    const PlyProperty& p = e.properties[size_t(i)];
    if (p.is_list) continue;
    const StandardVertexName* standard = nullptr;
    for (const StandardVertexName& s : kStandardVertexNames)
      if (p.name == s.name) standard = &s;
    if (standard && standard->slot && l.*(standard->slot) < 0)
      l.*(standard->slot) = i;
    else if (standard && !standard->slot)
      l.alpha = true;
    else
      l.scalars.push_back(i);  // a field, or a second name for a slot already filled
  }
  // Part of a normal, a colour or a texture coordinate (a lone u) is a field, not dropped.
  for (const std::vector<int*>& group :
       {std::vector<int*>{&l.nx, &l.ny, &l.nz}, {&l.r, &l.g, &l.b}, {&l.u, &l.v}}) {
    if (std::all_of(group.begin(), group.end(), [](const int* s) { return *s >= 0; })) continue;
    for (int* s : group)
      if (*s >= 0) l.scalars.push_back(*s), *s = -1;
  }
  std::sort(l.scalars.begin(), l.scalars.end());
  if (l.r >= 0) l.color_is_integer = is_integer(e.properties[size_t(l.r)].type);
  return l;
}

void add_vertex(PolygonSoup& soup, const VertexLayout& vl, const std::vector<double>& values) {
  auto at = [&](int i) { return values[size_t(i)]; };
  soup.positions.emplace_back(at(vl.x), at(vl.y), at(vl.z));
  if (vl.nx >= 0 && vl.ny >= 0 && vl.nz >= 0)
    soup.normals.emplace_back(at(vl.nx), at(vl.ny), at(vl.nz));
  if (vl.r >= 0 && vl.g >= 0 && vl.b >= 0) {
    const double s = vl.color_is_integer ? 1.0 / 255.0 : 1.0;
    soup.colors.push_back(unit_rgb(at(vl.r) * s, at(vl.g) * s, at(vl.b) * s));
  }
  if (vl.u >= 0 && vl.v >= 0) soup.texcoords.emplace_back(at(vl.u), at(vl.v));
  for (size_t s = 0; s < vl.scalars.size(); ++s)
    soup.vertex_scalars[s].values.push_back(at(vl.scalars[s]));
}

}  // namespace

PolygonSoup read_ply(ByteView bytes) {
  // --- header
  TextScanner h(bytes, "PLY header");
  if (!h.next_line() || h.token() != "ply")
    throw IoError("PLY: the file does not start with 'ply'");
  PlyEncoding encoding = PlyEncoding::Ascii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  for (;;) {
    if (!h.next_line()) throw IoError("PLY: the header has no end_header line");
    if (h.at_line_end(false)) continue;
    const std::string_view key = h.token();
    if (key == "format") {
      const std::string_view f = h.token();
      if (f == "ascii")
        encoding = PlyEncoding::Ascii;
      else if (f == "binary_little_endian")
        encoding = PlyEncoding::BinaryLittle;
      else if (f == "binary_big_endian")
        encoding = PlyEncoding::BinaryBig;
      else
        h.fail("unknown format '" + std::string(f.substr(0, 40)) + "'");
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      e.name = std::string(h.token());
      const int64_t count = h.integer("the element count");
      if (count < 0) h.fail("element '" + e.name + "' has a negative count");
      e.count = uint64_t(count);
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) h.fail("a property comes before any element");
      PlyProperty p;
      std::string_view t = h.token();
      if (t == "list") {
        p.is_list = true;
        const std::string_view ct = h.token();
        if (!parse_type(ct, p.count_type) || !is_integer(p.count_type))
          h.fail("unknown list count type '" + std::string(ct.substr(0, 40)) + "'");
        t = h.token();
      }
      if (!parse_type(t, p.type))
        h.fail("unknown property type '" + std::string(t.substr(0, 40)) + "'");
      p.name = std::string(h.token());
      if (p.name.empty()) h.fail("a property has no name");
      for (const PlyProperty& other : elements.back().properties)
        if (other.name == p.name)
          h.fail("element '" + elements.back().name + "' has two properties named '" +
                 p.name.substr(0, 40) + "'");
      elements.back().properties.push_back(std::move(p));
    } else if (key == "end_header") {
      break;
    } else if (key != "comment" && key != "obj_info") {
      h.fail("unexpected header line starting with '" + std::string(key.substr(0, 40)) + "'");
    }
  }
  if (!have_format) throw IoError("PLY: the header has no format line");
  // Entries without properties take no bytes, so nothing bounds their count: refuse them.
  for (const PlyElement& e : elements)
    if (e.properties.empty() && e.count > 0)
      throw IoError("PLY: element '" + e.name.substr(0, 40) + "' has " +
                    count_with_separators(e.count) + " entries but no properties");
  const size_t body = h.offset_after_line();

  // Counts are trusted only as far as the body can hold them: allocations follow the bytes
  // that are there, and a body that ends early keeps the entries it holds.
  const size_t body_size = bytes.size - body;
  auto entries_that_fit = [&](const PlyElement& e) {
    size_t min_size = 0;
    for (const PlyProperty& p : e.properties)
      min_size += p.is_list ? type_size(p.count_type) : type_size(p.type);
    if (encoding == PlyEncoding::Ascii) min_size = 2;
    return size_t(std::min<uint64_t>(e.count, min_size ? body_size / min_size + 1 : 0));
  };

  // --- body
  PolygonSoup soup;
  PlyValueReader in(bytes, body, h.line_number(), encoding);
  bool have_vertices = false;
  std::vector<int64_t> strip;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    const bool is_strips = e.name == "tristrips";
    const size_t fit = entries_that_fit(e);
    VertexLayout vl;
    if (is_vertex) {
      if (have_vertices) throw IoError("PLY: the file has two vertex elements");
      have_vertices = true;
      vl = vertex_layout(e);
      if (vl.x < 0 || vl.y < 0 || vl.z < 0)
        throw IoError("PLY: the vertex element has no x, y and z properties");
      soup.positions.reserve(fit);
      for (int i : vl.scalars) soup.vertex_scalars.push_back({e.properties[size_t(i)].name, {}});
      if (vl.alpha) soup.warnings.push_back("PLY: the vertex alpha channel is not kept");
    } else if (!is_face && !is_strips) {
      soup.warnings.push_back("PLY: element '" + e.name.substr(0, 40) + "' (" +
                              count_with_separators(e.count) + " entries) is not read");
    }
    int face_list = -1, texcoord_list = -1;
    std::vector<int> face_scalars;
    if (is_face || is_strips) {
      for (int i = 0; i < int(e.properties.size()); ++i) {
        const PlyProperty& p = e.properties[size_t(i)];
        if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") && face_list < 0)
          face_list = i;
        else if (is_face && p.is_list && p.name == "texcoord" && texcoord_list < 0)
          texcoord_list = i;
        else if (is_face && !p.is_list)
          face_scalars.push_back(i);
        else
          soup.warnings.push_back("PLY: the " + e.name + " property '" + p.name.substr(0, 40) +
                                  "' is not read");
      }
      if (face_list < 0)
        throw IoError("PLY: the " + e.name + " element has no vertex_indices list");
      soup.face_offsets.reserve(soup.face_offsets.size() + fit);
      for (int i : face_scalars) soup.face_scalars.push_back({e.properties[size_t(i)].name, {}});
    } else if (is_vertex) {
      for (const PlyProperty& p : e.properties)
        if (p.is_list)
          soup.warnings.push_back("PLY: the vertex list property '" + p.name.substr(0, 40) +
                                  "' is not read");
    }
    std::vector<double> values(e.properties.size());
    std::vector<Eigen::Vector2d> face_tex;
    uint64_t k = 0;
    try {
      for (; k < e.count; ++k) {
        in.begin_element();
        for (size_t pi = 0; pi < e.properties.size(); ++pi) {
          const PlyProperty& p = e.properties[pi];
          if (!p.is_list) {
            values[pi] = in.read(p.type, "a property value");
            continue;
          }
          const double count = in.read(p.count_type, "a list length");
          if (count < 0)
            throw IoError("PLY: element '" + e.name + "' " + std::to_string(k) +
                          " has a negative list length");
          const uint64_t n = uint64_t(count);
          if (!in.ascii() && n * type_size(p.type) > in.remaining()) throw EndOfData{};
          if (is_face && int(pi) == face_list) {
            if (n < 3)
              throw IoError("PLY: face " + std::to_string(k) + " has " + std::to_string(n) +
                            " vertices; a face needs at least 3");
            for (uint64_t c = 0; c < n; ++c) {
              const double v = in.read(p.type, "a vertex index");
              if (v < 0 || v > double(UINT32_MAX - 1))
                throw IoError("PLY: face " + std::to_string(k) + " has the invalid vertex index " +
                              std::to_string(int64_t(v)));
              soup.face_vertices.push_back(uint32_t(v));
            }
          } else if (is_strips && int(pi) == face_list) {
            // -1 restarts a strip; stored as an unsigned type it reads as that type's maximum.
            const double restart_unsigned = p.type == PlyType::Uint32
                                                ? double(UINT32_MAX)
                                                : (p.type == PlyType::Uint16 ? 65535.0 : -1.0);
            strip.clear();
            for (uint64_t c = 0; c < n; ++c) {
              const double v = in.read(p.type, "a strip vertex index");
              if (v == -1 || v == restart_unsigned) {
                strip.push_back(-1);
              } else if (v < 0 || v > double(UINT32_MAX - 1)) {
                throw IoError("PLY: strip " + std::to_string(k) + " has the invalid vertex index " +
                              std::to_string(int64_t(v)));
              } else {
                strip.push_back(int64_t(v));
              }
            }
          } else if (is_face && int(pi) == texcoord_list) {
            face_tex.clear();
            double uv[2];
            for (uint64_t c = 0; c < n; ++c) {
              uv[c & 1] = in.read(p.type, "a texture coordinate");
              if (c & 1) face_tex.emplace_back(uv[0], uv[1]);
            }
          } else {
            for (uint64_t c = 0; c < n; ++c) in.read(p.type, "a list entry");
          }
        }
        if (is_vertex) {
          add_vertex(soup, vl, values);
        } else if (is_face) {
          if (texcoord_list >= 0) {
            const size_t corners = soup.face_vertices.size() - soup.face_offsets.back();
            for (size_t c = 0; c < corners; ++c)
              soup.corner_texcoords.push_back(c < face_tex.size() ? face_tex[c]
                                                                  : Eigen::Vector2d::Zero());
          }
          soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
          for (size_t s = 0; s < face_scalars.size(); ++s)
            soup.face_scalars[s].values.push_back(values[size_t(face_scalars[s])]);
        } else if (is_strips) {
          append_triangle_strip(soup, strip.data(), strip.size(), true, -1);
        }
      }
    } catch (const EndOfData&) {
      // Keep the whole entries only; the faces after a cut vertex block cannot be used.
      soup.face_vertices.resize(soup.face_offsets.back());
      if (!soup.corner_texcoords.empty()) soup.corner_texcoords.resize(soup.face_vertices.size());
      if (is_vertex && k == 0)
        throw IoError("PLY: the file ends inside its vertex block (" + in.where() +
                      ") before the first of the " + count_with_separators(e.count) +
                      " vertices it declares");
      if (is_vertex)
        soup.warnings.push_back("PLY: " + ends_inside_vertices(in.where(), size_t(k), e.count));
      else if (is_face)
        soup.warnings.push_back("PLY: " + ends_inside_faces(in.where(), size_t(k), e.count));
      else
        soup.warnings.push_back("PLY: the file ends inside element '" + e.name.substr(0, 40) +
                                "' (" + in.where() + "); read " + count_with_separators(k) +
                                " of its " + count_with_separators(e.count) + " entries");
      break;
    }
  }
  if (!have_vertices) throw IoError("PLY: the file has no vertex element");
  return soup;
}

namespace {

class PlyWriter {
 public:
  explicit PlyWriter(bool binary) : binary_(binary) {}

  template <class T>
  void value(T v) {
    if (binary_) {
      char raw[sizeof(T)];
      std::memcpy(raw, &v, sizeof(T));
      out_.append(raw, sizeof(T));
    } else {
      if (!at_line_start_) out_ += ' ';
      if constexpr (std::is_floating_point_v<T>) {
        append_number(out_, v);
      } else if constexpr (std::is_signed_v<T>) {
        append_number(out_, int(v));
      } else {
        append_number(out_, uint64_t(v));
      }
      at_line_start_ = false;
    }
  }
  /// A real number as float or double, as the header declared it.
  void real(double v, bool as_float) {
    if (as_float)
      value(float(v));
    else
      value(v);
  }
  void end_element() {
    if (!binary_) {
      out_ += '\n';
      at_line_start_ = true;
    }
  }
  std::string& text() { return out_; }

 private:
  bool binary_;
  bool at_line_start_ = true;
  std::string out_;
};

// A field's property name: one word, and none the reader would take for something else (a
// field named "blue" beside the colours, or "alpha", which it drops) or that the element
// already has; such a name gets a numbered suffix. The name is added to `taken`.
std::string field_property_name(const std::string& field, std::vector<std::string>& taken) {
  std::string base;
  for (char c : field) base += std::isgraph(static_cast<unsigned char>(c)) ? c : '_';
  if (base.empty()) base = "field";
  std::string name = base;
  for (int k = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++k)
    name = base + "_" + std::to_string(k);
  taken.push_back(name);
  return name;
}

}  // namespace

std::vector<uint8_t> write_ply(const PolygonSoup& soup, bool binary) {
  // Positions are written as float when that loses nothing, as double otherwise; the other
  // attributes as float unless a value is beyond single precision's range.
  bool positions_fit_float = true;
  for (const auto& p : soup.positions)
    for (int k = 0; k < 3; ++k)
      if (double(float(p[k])) != p[k]) positions_fit_float = false;
  auto float_range = [](const auto& values, size_t per_element) {
    const size_t n = values.size() * per_element;
    return first_beyond_float(reinterpret_cast<const double*>(values.data()), n) == n;
  };
  const bool normals_float = float_range(soup.normals, 3),
             tex_float = float_range(soup.texcoords, 2),
             corner_tex_float = float_range(soup.corner_texcoords, 2);
  std::vector<bool> vertex_scalar_float, face_scalar_float;
  for (const auto& s : soup.vertex_scalars) vertex_scalar_float.push_back(float_range(s.values, 1));
  for (const auto& s : soup.face_scalars) face_scalar_float.push_back(float_range(s.values, 1));
  auto real_type = [](bool as_float) { return as_float ? "float" : "double"; };
  size_t max_face = 0;
  for (size_t f = 0; f < soup.num_faces(); ++f) max_face = std::max(max_face, soup.face_size(f));

  std::string header = "ply\nformat ";
  header += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  header += "comment written by Polylab\n";
  header += "element vertex " + std::to_string(soup.positions.size()) + "\n";
  const char* ptype = positions_fit_float ? "float" : "double";
  for (const char* c : {"x", "y", "z"}) header += std::string("property ") + ptype + " " + c + "\n";
  const bool normals = !soup.normals.empty(), colors = !soup.colors.empty(),
             tex = !soup.texcoords.empty(), corner_tex = !soup.corner_texcoords.empty();
  if (normals)
    for (const char* c : {"nx", "ny", "nz"})
      header += std::string("property ") + real_type(normals_float) + " " + c + "\n";
  if (colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (tex)
    for (const char* c : {"texture_u", "texture_v"})
      header += std::string("property ") + real_type(tex_float) + " " + c + "\n";
  std::vector<std::string> taken;
  for (const StandardVertexName& s : kStandardVertexNames) taken.push_back(s.name);
  for (size_t k = 0; k < soup.vertex_scalars.size(); ++k)
    header += std::string("property ") + real_type(vertex_scalar_float[k]) + " " +
              field_property_name(soup.vertex_scalars[k].name, taken) + "\n";
  if (soup.num_faces() > 0 || !soup.face_scalars.empty()) {
    header += "element face " + std::to_string(soup.num_faces()) + "\n";
    header += std::string("property list ") + (max_face > 255 ? "uint" : "uchar") +
              " int vertex_indices\n";
    if (corner_tex)
      header += std::string("property list ") + (max_face > 127 ? "uint" : "uchar") + " " +
                real_type(corner_tex_float) + " texcoord\n";
    taken.assign(std::begin(kStandardFaceNames), std::end(kStandardFaceNames));
    for (size_t k = 0; k < soup.face_scalars.size(); ++k)
      header += std::string("property ") + real_type(face_scalar_float[k]) + " " +
                field_property_name(soup.face_scalars[k].name, taken) + "\n";
  }
  header += "end_header\n";

  PlyWriter w(binary);
  w.text() = header;
  w.text().reserve(header.size() + soup.positions.size() * 16 + soup.face_vertices.size() * 5);
  for (size_t i = 0; i < soup.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) w.real(soup.positions[i][k], positions_fit_float);
    if (normals)
      for (int k = 0; k < 3; ++k) w.real(soup.normals[i][k], normals_float);
    if (colors)
      for (int k = 0; k < 3; ++k)
        w.value(uint8_t(std::lround(std::clamp(soup.colors[i][k], 0.0f, 1.0f) * 255.0f)));
    if (tex)
      for (int k = 0; k < 2; ++k) w.real(soup.texcoords[i][k], tex_float);
    for (size_t k = 0; k < soup.vertex_scalars.size(); ++k)
      w.real(soup.vertex_scalars[k].values[i], vertex_scalar_float[k]);
    w.end_element();
  }
  for (size_t f = 0; f < soup.num_faces(); ++f) {
    const size_t n = soup.face_size(f);
    if (max_face > 255)
      w.value(uint32_t(n));
    else
      w.value(uint8_t(n));
    for (uint32_t c = soup.face_offsets[f]; c < soup.face_offsets[f + 1]; ++c)
      w.value(int32_t(soup.face_vertices[c]));
    if (corner_tex) {
      if (max_face > 127)
        w.value(uint32_t(2 * n));
      else
        w.value(uint8_t(2 * n));
      for (uint32_t c = soup.face_offsets[f]; c < soup.face_offsets[f + 1]; ++c) {
        w.real(soup.corner_texcoords[c].x(), corner_tex_float);
        w.real(soup.corner_texcoords[c].y(), corner_tex_float);
      }
    }
    for (size_t k = 0; k < soup.face_scalars.size(); ++k)
      w.real(soup.face_scalars[k].values[f], face_scalar_float[k]);
    w.end_element();
  }
  return std::vector<uint8_t>(w.text().begin(), w.text().end());
}

}  // namespace polylab
