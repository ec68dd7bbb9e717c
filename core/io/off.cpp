#include <algorithm>
#include <string_view>

#include "core/io/formats.h"
#include "core/io/number_format.h"
#include "core/io/reader_notes.h"
#include "core/io/text_scanner.h"

namespace polylab {

namespace {

struct OffHeader {
  bool texcoords = false, colors = false, normals = false;
};

// Parses the keyword [ST][C][N][4][n]OFF.
bool parse_off_keyword(std::string_view k, OffHeader& h, std::string& unsupported) {
  if (k.size() < 3 || k.substr(k.size() - 3) != "OFF") return false;
  k.remove_suffix(3);
  if (k.substr(0, 2) == "ST") {
    h.texcoords = true;
    k.remove_prefix(2);
  }
  if (!k.empty() && k[0] == 'C') {
    h.colors = true;
    k.remove_prefix(1);
  }
  if (!k.empty() && k[0] == 'N') {
    h.normals = true;
    k.remove_prefix(1);
  }
  if (!k.empty() && (k[0] == '4' || k[0] == 'n')) {
    unsupported = "4D and n-dimensional OFF files are not supported";
    return true;
  }
  return k.empty();
}

bool next_content_line(TextScanner& s) {
  while (s.next_line())
    if (!s.at_line_end()) return true;
  return false;
}

// One vertex line: position, then the optional normal, colour and texture coordinates.
void read_off_vertex(TextScanner& s, const OffHeader& header, PolygonSoup& soup) {
  Eigen::Vector3d p;
  p.x() = s.number("an x coordinate");
  p.y() = s.number("a y coordinate");
  p.z() = s.number("a z coordinate");
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  if (header.normals) {
    n.x() = s.number("a normal x");
    n.y() = s.number("a normal y");
    n.z() = s.number("a normal z");
  }
  double rest[8];
  int count = 0;
  if (header.colors || header.texcoords)
    while (!s.at_line_end() && count < 8) rest[count++] = s.number("a colour or texture value");
  const int colour_values = count - (header.texcoords ? 2 : 0);
  if (header.texcoords && count < 2) s.fail("expected 2 texture coordinates");
  if (header.colors && colour_values != 3 && colour_values != 4)
    s.fail("expected 3 or 4 colour values, found " + std::to_string(colour_values));
  // Only a whole line is added, so a line cut off half way adds nothing.
  soup.positions.push_back(p);
  if (header.normals) soup.normals.push_back(n);
  if (header.texcoords) soup.texcoords.emplace_back(rest[count - 2], rest[count - 1]);
  if (header.colors) {
    const bool integers = rest[0] > 1 || rest[1] > 1 || rest[2] > 1;
    const double scale = integers ? 1.0 / 255.0 : 1.0;
    soup.colors.push_back(unit_rgb(rest[0] * scale, rest[1] * scale, rest[2] * scale));
  }
}

}  // namespace

PolygonSoup read_off(ByteView bytes) {
  TextScanner s(bytes, "OFF");
  if (!next_content_line(s)) throw IoError("OFF: the file is empty");
  OffHeader header;
  std::string unsupported;
  const std::string_view keyword = s.token();
  if (!parse_off_keyword(keyword, header, unsupported))
    s.fail("expected the OFF keyword, found '" + std::string(keyword.substr(0, 40)) + "'");
  if (!unsupported.empty()) s.fail(unsupported);
  if (!s.at_line_end()) {
    const std::string_view next = s.token();
    if (next == "BINARY") s.fail("binary OFF files are not supported");
    // Some writers put the counts on the keyword line; re-read the line from its start.
    s = TextScanner(bytes, "OFF");
    next_content_line(s);
    s.token();
  } else if (!next_content_line(s)) {
    s.fail("the file ends before the vertex and face counts");
  }
  const int64_t nv = s.integer("the vertex count");
  const int64_t nf = s.integer("the face count");
  if (nv < 0 || nf < 0) s.fail("the vertex and face counts must not be negative");
  // Each vertex needs at least 6 bytes ("0 0 0\n") and each face 8: allocations follow what the
  // file can hold, not what it claims.
  PolygonSoup soup;
  soup.positions.reserve(size_t(std::min<uint64_t>(uint64_t(nv), bytes.size / 6 + 1)));
  // A file that ends early keeps what it holds, and says where it ends: the last line of a
  // cut-off file may hold half an entry, which is dropped.
  auto where = [&] { return "line " + std::to_string(s.line_number()); };
  auto vertices_end = [&](int64_t i) {
    if (i == 0)
      throw IoError("OFF: the file ends inside its vertex block (" + where() +
                    ") before the first of the " + count_with_separators(uint64_t(nv)) +
                    " vertices it declares");
    soup.warnings.push_back("OFF: " + ends_inside_vertices(where(), size_t(i), uint64_t(nv)));
    return soup;
  };
  for (int64_t i = 0; i < nv; ++i) {
    if (!next_content_line(s)) return vertices_end(i);
    try {
      read_off_vertex(s, header, soup);
    } catch (const IoError&) {
      if (!s.line_is_cut()) throw;
      return vertices_end(i);
    }
  }
  soup.face_offsets.reserve(size_t(std::min<uint64_t>(uint64_t(nf), bytes.size / 8 + 1)) + 1);
  size_t coloured_faces = 0;
  for (int64_t f = 0; f < nf; ++f) {
    if (!next_content_line(s)) {
      soup.warnings.push_back("OFF: " + ends_inside_faces(where(), size_t(f), uint64_t(nf)));
      break;
    }
    const size_t corners = soup.face_vertices.size();
    try {
      const int64_t k = s.integer("the number of vertices of a face");
      if (k < 3) s.fail("a face needs at least 3 vertices, this one declares " + std::to_string(k));
      if (uint64_t(k) > bytes.size) s.fail("a face declares " + std::to_string(k) + " vertices");
      for (int64_t c = 0; c < k; ++c) {
        const int64_t v = s.integer("a vertex index");
        if (v < 0 || v >= nv)
          s.fail("vertex index " + std::to_string(v) + " is out of range (the file has " +
                 std::to_string(nv) + " vertices)");
        soup.face_vertices.push_back(uint32_t(v));
      }
    } catch (const IoError&) {
      if (!s.line_is_cut()) throw;
      soup.face_vertices.resize(corners);
      soup.warnings.push_back("OFF: " + ends_inside_faces(where(), size_t(f), uint64_t(nf)));
      break;
    }
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
    coloured_faces += !s.at_line_end();  // a face colour may follow
  }
  if (coloured_faces > 0)
    soup.warnings.push_back("OFF: the colours of " + count_with_separators(coloured_faces) +
                            " faces are not kept (only vertex colours are)");
  return soup;
}

std::vector<uint8_t> write_off(const PolygonSoup& soup) {
  std::string out;
  out.reserve(soup.positions.size() * 40 + soup.face_vertices.size() * 10 + 64);
  const bool st = !soup.texcoords.empty(), c = !soup.colors.empty(), n = !soup.normals.empty();
  out += st ? "ST" : "";
  out += c ? "C" : "";
  out += n ? "N" : "";
  out += "OFF\n";
  append_number(out, uint64_t(soup.positions.size()));
  out += ' ';
  append_number(out, uint64_t(soup.num_faces()));
  out += " 0\n";
  for (size_t i = 0; i < soup.positions.size(); ++i) {
    append_vector(out, soup.positions[i], false);
    if (n) append_vector(out, soup.normals[i]);
    if (c) {
      append_vector(out, soup.colors[i]);
      out += " 1";
    }
    if (st) append_vector(out, soup.texcoords[i]);
    out += '\n';
  }
  for (size_t f = 0; f < soup.num_faces(); ++f) {
    append_number(out, uint64_t(soup.face_size(f)));
    for (uint32_t k = soup.face_offsets[f]; k < soup.face_offsets[f + 1]; ++k) {
      out += ' ';
      append_number(out, soup.face_vertices[k]);
    }
    out += '\n';
  }
  return std::vector<uint8_t>(out.begin(), out.end());
}

}  // namespace polylab
