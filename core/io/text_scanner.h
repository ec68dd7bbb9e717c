// Line-oriented tokenizer for the text formats (OBJ, OFF, ASCII PLY and STL, XYZ). It counts
// lines so every error names one, parses numbers without allocating, and never reads past the
// end of the buffer.
#pragma once

#include <string>
#include <string_view>

#include "core/io/bytes.h"

namespace polylab {

/// Parses a decimal floating-point number occupying exactly [begin, end). Returns false if the
/// text is not a number. Correctly rounded: a fast exact path (Clinger 1990) for up to 15
/// significant digits and small exponents, strtod otherwise. Accepts inf and nan.
bool parse_double(const char* begin, const char* end, double& out);

/// Parses a decimal integer with optional sign occupying exactly [begin, end).
bool parse_int64(const char* begin, const char* end, int64_t& out);

class TextScanner {
 public:
  /// Scans from byte `offset`; `lines_before` is the number of lines that precede it, so line
  /// numbers in messages count from the start of the file.
  TextScanner(ByteView bytes, const char* format, size_t offset = 0, size_t lines_before = 0);

  /// Moves to the next line (the first call moves to the first line). False at the end.
  bool next_line();
  size_t line_number() const { return line_; }
  /// Skips blanks; true if the current line has no more tokens (or a '#' comment starts).
  bool at_line_end(bool hash_comments = true);
  /// The next blank-separated token of the current line (empty at the line end).
  std::string_view token();
  /// The rest of the current line, trimmed.
  std::string_view rest();
  /// Parses the next token as a finite number; `what` describes it for the error message.
  double number(const char* what);
  int64_t integer(const char* what);
  /// The byte offset where the next line begins (for formats mixing text and binary).
  size_t offset_after_line() const { return line_end_next_; }
  /// True when the current line runs into the end of the buffer with no line break: the last
  /// line of a file that was cut off (or merely lacks its final newline).
  bool line_is_cut() const { return line_end_ == end_; }

  [[noreturn]] void fail(const std::string& message) const;

 private:
  const char* begin_;
  const char* end_;
  const char* line_begin_ = nullptr;
  const char* line_end_ = nullptr;
  const char* pos_ = nullptr;
  size_t line_end_next_ = 0;
  size_t line_ = 0;
  size_t next_offset_;
  const char* format_;
};

}  // namespace polylab
