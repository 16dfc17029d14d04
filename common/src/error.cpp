#include "delam/common/error.hpp"

#include <fmt/format.h>

#include <new>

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
    : Error(fmt::format("{}: {} = {}: {}", location(file, line), key, value, reason)),
      file_(file),
      line_(line),
      key_(key),
      value_(value),
      reason_(reason) {}

InputError::InputError(std::string_view file, int line, std::string_view reason)
    : Error(fmt::format("{}: {}", location(file, line), reason)),
      file_(file),
      line_(line),
      reason_(reason) {}

std::string failure_reason(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
  } catch (const std::bad_array_new_length& e) {
    return fmt::format("out of memory: an array too large to allocate ({})", e.what());
  } catch (const std::bad_alloc& e) {
    return fmt::format("out of memory ({})", e.what());
  } catch (const std::exception& e) {
    return one_line(e.what());
  } catch (...) {
    return "unknown exception";
  }
  return "unknown failure";
}

}  // namespace delam
