#pragma once
// Errors delam reports to users. Every message is a single line that names what is wrong
// (file, line, key, value) so that the CLI can print it verbatim and exit non-zero.
#include <exception>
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

  /// The parts of the message, for callers that report them separately (the Python module's
  /// delam.Error attributes); key and value are empty for the two-part form.
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string key_, value_, reason_;
};

/// One line saying why `error` ended a command or run: its what(), with std::bad_alloc and
/// std::bad_array_new_length said as running out of memory, anything else "unknown exception".
std::string failure_reason(std::exception_ptr error);

/// Collapse newlines/tabs so that any text fits on one message line.
std::string one_line(std::string_view text);

}  // namespace delam
