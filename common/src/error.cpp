#include "delam/common/error.hpp"

#include <fmt/format.h>

namespace delam {

std::string one_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool space = false;
  for (char c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == ' ' && space) continue;
    space = (c == ' ');
    out.push_back(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

Error::Error(const std::string& message) : std::runtime_error(one_line(message)) {}

static std::string location(std::string_view file, int line) {
  return line > 0 ? fmt::format("{}:{}", file, line) : std::string(file);
}

InputError::InputError(std::string_view file, int line, std::string_view key,
                       std::string_view value, std::string_view reason)
    : Error(fmt::format("{}: {} = {}: {}", location(file, line), key, value, reason)) {}

InputError::InputError(std::string_view file, int line, std::string_view reason)
    : Error(fmt::format("{}: {}", location(file, line), reason)) {}

}  // namespace delam
