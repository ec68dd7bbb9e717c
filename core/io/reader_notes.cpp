#include "core/io/reader_notes.h"

namespace polylab {

std::string count_with_separators(uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string ends_inside_vertices(const std::string& where, size_t loaded, uint64_t declared) {
  std::string text = "the file ends inside its vertex block (" + where + "); loaded " +
                     count_with_separators(loaded);
  if (declared > 0) text += " of its " + count_with_separators(declared);
  return text + (loaded == 1 && declared == 0 ? " vertex" : " vertices") + " as a point cloud";
}

std::string ends_inside_faces(const std::string& where, size_t loaded, uint64_t declared) {
  std::string text = "the file ends inside its face block (" + where + "); loaded " +
                     count_with_separators(loaded);
  if (declared > 0) return text + " of its " + count_with_separators(declared) + " faces";
  return text + (loaded == 1 ? " face" : " faces") + " and dropped the one cut off";
}

size_t append_triangle_strip(PolygonSoup& soup, const int64_t* strip, size_t count,
                             bool use_restart, int64_t restart) {
  size_t degenerate = 0;
  size_t start = 0;  // index in `strip` where the current strip began
  for (size_t k = 0; k < count; ++k) {
    if (use_restart && strip[k] == restart) {
      start = k + 1;
      continue;
    }
    if (k < start + 2) continue;
    const int64_t a = strip[k - 2], b = strip[k - 1], c = strip[k];
    if (a == b || b == c || a == c) {
      ++degenerate;
      continue;
    }
    // Odd triangles of a strip run the other way round; flipping them keeps one orientation.
    if ((k - start) % 2 == 0)
      soup.add_face({uint32_t(a), uint32_t(b), uint32_t(c)});
    else
      soup.add_face({uint32_t(b), uint32_t(a), uint32_t(c)});
  }
  return degenerate;
}

}  // namespace polylab
