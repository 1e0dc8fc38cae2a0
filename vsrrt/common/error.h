#pragma once
// The one exception type of the project, for misuse by a caller and for bad input.

#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace vsrrt {

/// Thrown on misuse or bad input; the message names the offending file, field or value.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Throws vsrrt::Error with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void Throw(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace vsrrt
