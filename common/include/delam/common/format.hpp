#pragma once
// Appending formatted text to a buffer (fmt, compile-time checked format strings).
#include <fmt/format.h>

#include <iterator>
#include <utility>

namespace delam {

template <class... Args>
void append(fmt::memory_buffer& buffer, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::back_inserter(buffer), format, std::forward<Args>(args)...);
}

}  // namespace delam
