#pragma once
// Errors delam reports to users. Every message is a single line that names what is wrong
// (file, line, key, value) so that the CLI can print it verbatim and exit non-zero.
#include <stdexcept>
#include <string>
#include <string_view>

namespace delam {

/// A failure the user can act on; what() is one line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
};

/// Bad input in a file: "FILE:LINE: KEY = VALUE: REASON" (line 0 = unknown, omitted).
class InputError : public Error {
 public:
  InputError(std::string_view file, int line, std::string_view key, std::string_view value,
             std::string_view reason);
  InputError(std::string_view file, int line, std::string_view reason);
};

/// Collapse newlines/tabs so that any text fits on one message line.
std::string one_line(std::string_view text);

}  // namespace delam
