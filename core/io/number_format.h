// Shortest round-trip text for numbers, used by every text writer so that a file written and
// read again gives back the same doubles.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace polylab {

namespace detail {
// Fewest significant digits (from `lo` up to `hi`) whose text parses back to exactly v.
// Used where the C++ library lacks floating-point std::to_chars (libc++ in Emscripten 3.1.6).
template <class T>
void append_shortest_by_search(std::string& out, T v, int lo, int hi) {
  char buffer[40];
  for (int digits = lo; digits <= hi; ++digits) {
    int n = std::snprintf(buffer, sizeof(buffer), "%.*g", digits, double(v));
    if (digits == hi || T(std::strtod(buffer, nullptr)) == v) {
      out.append(buffer, size_t(n));
      return;
    }
  }
}
}  // namespace detail

inline void append_number(std::string& out, double v) {
  if (v == 0) v = 0;  // no "-0"
#if defined(__cpp_lib_to_chars)
  char buffer[32];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  out.append(buffer, result.ptr);
#else
  if (double(float(v)) == v)
    detail::append_shortest_by_search(out, float(v), 6, 9);  // data that came from floats
  else
    detail::append_shortest_by_search(out, v, 15, 17);
#endif
}

/// The shortest text that reads back as v, for messages.
inline std::string number_string(double v) {
  std::string text;
  append_number(text, v);
  return text;
}

inline void append_number(std::string& out, float v) {
  if (v == 0) v = 0;
#if defined(__cpp_lib_to_chars)
  char buffer[32];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  out.append(buffer, result.ptr);
#else
  detail::append_shortest_by_search(out, v, 6, 9);
#endif
}

inline void append_number(std::string& out, uint64_t v) {
  char buffer[24];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  out.append(buffer, result.ptr);
}
inline void append_number(std::string& out, uint32_t v) {
  append_number(out, uint64_t(v));
}
inline void append_number(std::string& out, int v) {
  if (v < 0) out.push_back('-');
  append_number(out, uint64_t(v < 0 ? -int64_t(v) : int64_t(v)));
}

/// Appends the coefficients of an Eigen vector, each preceded by `separator` (the first one
/// too, unless `leading` is false).
template <class Vector>
void append_vector(std::string& out, const Vector& v, bool leading = true, char separator = ' ') {
  for (int k = 0; k < int(v.size()); ++k) {
    if (leading || k) out += separator;
    append_number(out, v[k]);
  }
}

}  // namespace polylab
