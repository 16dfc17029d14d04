#pragma once
// Small helpers for strict, fast parsing of whitespace-separated text lines.
#include <charconv>
#include <cstdint>
#include <string_view>
#include <vector>

namespace delam::io {

/// Split on blanks (space/tab), dropping a trailing "# comment".
void split_fields(std::string_view line, std::vector<std::string_view>& out);
std::string_view trim(std::string_view s);
bool parse_double(std::string_view s, double& out);
bool parse_int(std::string_view s, std::int64_t& out);

/// Iterates the lines of an in-memory buffer, counting from 1.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  int line_number() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

}  // namespace delam::io
