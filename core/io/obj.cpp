#include <algorithm>
#include <cctype>
#include <map>
#include <string_view>
#include <unordered_map>

#include "core/io/formats.h"
#include "core/io/number_format.h"
#include "core/io/reader_notes.h"
#include "core/io/text_scanner.h"

namespace polylab {

namespace {

// Resolves a 1-based or negative (relative) OBJ index against the current count. Returns a
// 0-based index; positive indices may refer to elements defined later and are checked at the
// end of the file.
int64_t resolve_index(TextScanner& s, std::string_view text, size_t count, const char* what) {
  int64_t i;
  if (!parse_int64(text.data(), text.data() + text.size(), i))
    s.fail(std::string("expected a ") + what + " index, found '" + std::string(text.substr(0, 40)) +
           "'");
  if (i == 0) s.fail(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
  if (i < 0) {
    if (-i > int64_t(count))
      s.fail(std::string("relative ") + what + " index " + std::to_string(i) + " but only " +
             std::to_string(count) + " are defined so far");
    return int64_t(count) + i;
  }
  return i - 1;
}

// The counts some exporters write in a header comment ("# Vertices: 35947" from MeshLab,
// "# 8 vertices" from others, "# 1839 vertices, 3674 faces" from Polylab): with them a file
// cut off at a line break can still be told from a complete one.
struct DeclaredCounts {
  uint64_t vertices = 0, faces = 0;
};

void read_declared_counts(const std::string& comment, DeclaredCounts& out) {
  std::vector<std::string> words;
  std::string word;
  for (char c : comment + " ") {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      word += char(std::tolower(static_cast<unsigned char>(c)));
    } else {
      if (!word.empty()) words.push_back(word);
      word.clear();
      if (c == ':') words.push_back(":");
    }
  }
  auto number_at = [&](size_t i, uint64_t& n) {
    if (i >= words.size() || words[i].empty() ||
        !std::isdigit(static_cast<unsigned char>(words[i][0])))
      return false;
    int64_t v;
    if (!parse_int64(words[i].data(), words[i].data() + words[i].size(), v) || v < 0) return false;
    n = uint64_t(v);
    return true;
  };
  for (size_t i = 0; i < words.size(); ++i) {
    uint64_t* slot = nullptr;
    if (words[i] == "vertices" || words[i] == "verts")
      slot = &out.vertices;
    else if (words[i] == "faces" || words[i] == "triangles" || words[i] == "polygons")
      slot = &out.faces;
    if (!slot) continue;
    uint64_t n = 0;
    const bool after = i + 1 < words.size() && words[i + 1] == ":";
    if ((after && number_at(i + 2, n)) || (i > 0 && number_at(i - 1, n))) *slot = n;
  }
}

// Statements that carry no surface geometry: groups, objects, smoothing groups, materials.
bool is_ignorable_statement(std::string_view key) {
  return key == "o" || key == "g" || key == "s" || key == "usemtl" || key == "mg";
}

const char* statement_meaning(const std::string& key) {
  if (key == "l") return "polylines are not read";
  if (key == "p") return "point elements are not read";
  if (key == "vp" || key == "cstype" || key == "deg" || key == "curv" || key == "curv2" ||
      key == "surf" || key == "parm" || key == "trim" || key == "hole" || key == "end" ||
      key == "bmat" || key == "step" || key == "sp" || key == "con")
    return "free-form curves and surfaces are not read";
  return "not understood";
}

struct PendingCheck {
  int64_t index = -1;
  size_t line = 0;
};

}  // namespace

PolygonSoup read_obj(ByteView bytes) {
  TextScanner s(bytes, "OBJ");
  PolygonSoup soup;
  std::vector<Eigen::Vector2d> vt;
  std::vector<Eigen::Vector3d> vn;
  std::vector<int64_t> corner_vt, corner_vn;
  bool any_vt = false, any_vn = false;
  size_t colored_vertices = 0;
  PendingCheck max_v, max_vt, max_vn;
  DeclaredCounts declared;
  std::map<std::string, size_t, std::less<>> skipped;  // statement -> lines
  std::string material_library;
  bool cut = false;  // the last line is unterminated and holds half a statement or a vertex
  size_t cut_line = 0;

  while (s.next_line()) {
    if (s.at_line_end(false)) continue;
    const std::string_view key = s.token();
    if (key[0] == '#') {
      read_declared_counts(std::string(key.substr(1)) + " " + std::string(s.rest()), declared);
      continue;
    }
    // The last line of a file that was cut off may hold half a statement: it is dropped (and
    // the load says so) instead of failing the whole file.
    const bool last_line = s.line_is_cut();
    const size_t n_positions = soup.positions.size(), n_colors = soup.colors.size(),
                 n_vt = vt.size(), n_vn = vn.size(), n_corners = soup.face_vertices.size();
    const PendingCheck checks[3] = {max_v, max_vt, max_vn};
    try {
      if (key == "v") {
        Eigen::Vector3d p;
        p.x() = s.number("an x coordinate");
        p.y() = s.number("a y coordinate");
        p.z() = s.number("a z coordinate");
        soup.positions.push_back(p);
        if (!s.at_line_end()) {
          // Either a homogeneous w (ignored) or the common r g b extension.
          const double a = s.number("a vertex colour or w");
          if (!s.at_line_end()) {
            const double g = s.number("a green value"), b = s.number("a blue value");
            soup.colors.resize(soup.positions.size(), Eigen::Vector3f(1, 1, 1));
            soup.colors.back() = unit_rgb(a, g, b);
            ++colored_vertices;
          }
        }
      } else if (key == "vt") {
        Eigen::Vector2d t(s.number("a u texture coordinate"), 0.0);
        if (!s.at_line_end()) t.y() = s.number("a v texture coordinate");
        vt.push_back(t);
      } else if (key == "vn") {
        Eigen::Vector3d n;
        n.x() = s.number("a normal x");
        n.y() = s.number("a normal y");
        n.z() = s.number("a normal z");
        vn.push_back(n);
      } else if (key == "f" || key == "fo") {
        size_t corners = 0;
        while (!s.at_line_end()) {
          const std::string_view t = s.token();
          const size_t slash1 = t.find('/');
          const std::string_view vpart = t.substr(0, slash1);
          const int64_t v = resolve_index(s, vpart, soup.positions.size(), "vertex");
          if (v > max_v.index) max_v = {v, s.line_number()};
          int64_t ti = -1, ni = -1;
          if (slash1 != std::string_view::npos) {
            const std::string_view rest = t.substr(slash1 + 1);
            const size_t slash2 = rest.find('/');
            const std::string_view tpart = rest.substr(0, slash2);
            if (!tpart.empty()) {
              ti = resolve_index(s, tpart, vt.size(), "texture coordinate");
              if (ti > max_vt.index) max_vt = {ti, s.line_number()};
              any_vt = true;
            }
            if (slash2 != std::string_view::npos) {
              ni = resolve_index(s, rest.substr(slash2 + 1), vn.size(), "normal");
              if (ni > max_vn.index) max_vn = {ni, s.line_number()};
              any_vn = true;
            }
          }
          soup.face_vertices.push_back(uint32_t(v));
          corner_vt.push_back(ti);
          corner_vn.push_back(ni);
          ++corners;
        }
        if (corners < 3)
          s.fail("a face needs at least 3 vertices, this one has " + std::to_string(corners));
        soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
      } else if (key == "mtllib") {
        material_library = std::string(s.rest().substr(0, 80));
      } else if (!is_ignorable_statement(key)) {
        ++skipped[std::string(key.substr(0, 24))];
      }
    } catch (const IoError&) {
      if (!last_line) throw;
      soup.positions.resize(n_positions);
      soup.colors.resize(n_colors);
      colored_vertices = std::min(colored_vertices, n_colors);
      vt.resize(n_vt);
      vn.resize(n_vn);
      soup.face_vertices.resize(n_corners);
      corner_vt.resize(n_corners);
      corner_vn.resize(n_corners);
      max_v = checks[0];
      max_vt = checks[1];
      max_vn = checks[2];
      cut = true;
      cut_line = s.line_number();
      break;
    }
    if (last_line && key == "v" && soup.num_faces() == 0) {
      cut = true;
      cut_line = s.line_number();
    }
  }

  // A file cut off inside its vertex block is a point cloud with a warning, not silently one.
  const size_t faces = soup.num_faces();
  const std::string where = "line " + std::to_string(cut ? cut_line : s.line_number());
  if (faces == 0 && (cut || declared.vertices > soup.positions.size())) {
    soup.warnings.push_back("OBJ: " + ends_inside_vertices(where, soup.positions.size(),
                                                           declared.vertices > soup.positions.size()
                                                               ? declared.vertices
                                                               : 0));
  } else if (faces > 0 && (cut || declared.faces > faces)) {
    soup.warnings.push_back(
        "OBJ: " + ends_inside_faces(where, faces, declared.faces > faces ? declared.faces : 0));
  }
  for (const auto& [statement, lines] : skipped)
    soup.warnings.push_back("OBJ: skipped " + count_with_separators(lines) + " '" + statement +
                            "' " + (lines == 1 ? "line" : "lines") + " (" +
                            statement_meaning(statement) + ")");
  if (!material_library.empty())
    soup.warnings.push_back("OBJ: materials (mtllib " + material_library + ") are not loaded");

  auto check = [](const PendingCheck& c, size_t count, const char* what) {
    if (c.index >= int64_t(count))
      throw IoError("OBJ line " + std::to_string(c.line) + ": " + what + " index " +
                    std::to_string(c.index + 1) + " is out of range (the file defines " +
                    std::to_string(count) + ")");
  };
  check(max_v, soup.positions.size(), "vertex");
  check(max_vt, vt.size(), "texture coordinate");
  check(max_vn, vn.size(), "normal");
  if (soup.positions.empty()) throw IoError("OBJ: the file defines no vertices");

  if (colored_vertices != soup.positions.size()) soup.colors.clear();
  if (any_vt) {
    soup.corner_texcoords.reserve(corner_vt.size());
    for (int64_t t : corner_vt)
      soup.corner_texcoords.push_back(t >= 0 ? vt[size_t(t)] : Eigen::Vector2d::Zero());
  }
  if (any_vn) {
    soup.normals.assign(soup.positions.size(), Eigen::Vector3d::Zero());
    for (size_t c = 0; c < corner_vn.size(); ++c)
      if (corner_vn[c] >= 0) soup.normals[soup.face_vertices[c]] += vn[size_t(corner_vn[c])];
    for (auto& n : soup.normals) n = unit_normal(n);
  } else if (!vn.empty() && vn.size() == soup.positions.size()) {
    soup.normals = vn;  // normals listed per vertex without face references (point clouds)
  }
  return soup;
}

std::vector<uint8_t> write_obj(const PolygonSoup& soup) {
  std::string out;
  out.reserve(soup.positions.size() * 40 + soup.face_vertices.size() * 12 + 64);
  out += "# written by Polylab: " + std::to_string(soup.positions.size()) + " vertices, " +
         std::to_string(soup.num_faces()) + " faces\n";
  const bool colors = !soup.colors.empty();
  for (size_t i = 0; i < soup.positions.size(); ++i) {
    const auto& p = soup.positions[i];
    out += 'v';
    append_vector(out, p);
    if (colors) append_vector(out, soup.colors[i]);
    out += '\n';
  }
  // Texture coordinates: per corner (deduplicated) or per vertex.
  std::vector<uint32_t> corner_vt;
  const bool per_corner = !soup.corner_texcoords.empty();
  const bool per_vertex = !per_corner && !soup.texcoords.empty();
  auto write_vt = [&](const Eigen::Vector2d& t) {
    out += "vt";
    append_vector(out, t);
    out += '\n';
  };
  if (per_corner) {
    struct Hash {
      size_t operator()(const std::pair<double, double>& p) const {
        return std::hash<double>()(p.first) * 31 + std::hash<double>()(p.second);
      }
    };
    std::unordered_map<std::pair<double, double>, uint32_t, Hash> index;
    corner_vt.reserve(soup.corner_texcoords.size());
    for (const auto& t : soup.corner_texcoords) {
      auto [it, inserted] = index.emplace(std::make_pair(t.x(), t.y()), uint32_t(index.size()));
      if (inserted) write_vt(t);
      corner_vt.push_back(it->second);
    }
  } else if (per_vertex) {
    for (const auto& t : soup.texcoords) write_vt(t);
  }
  const bool normals = !soup.normals.empty();
  for (const auto& n : soup.normals) {
    out += "vn";
    append_vector(out, n);
    out += '\n';
  }
  for (size_t f = 0; f < soup.num_faces(); ++f) {
    out += 'f';
    for (uint32_t c = soup.face_offsets[f]; c < soup.face_offsets[f + 1]; ++c) {
      const uint32_t v = soup.face_vertices[c] + 1;
      out += ' ';
      append_number(out, v);
      if (per_corner || per_vertex || normals) {
        out += '/';
        if (per_corner) append_number(out, corner_vt[c] + 1);
        if (per_vertex) append_number(out, v);
        if (normals) {
          out += '/';
          append_number(out, v);
        }
      }
    }
    out += '\n';
  }
  return std::vector<uint8_t>(out.begin(), out.end());
}

}  // namespace polylab
