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

/// Runs `f`; a vsrrt::Error it throws is thrown again with "`context`: " in front of its message, unless
/// the message already starts with `context` (e.g. validating parameters read from a named file).
template <typename F>
auto WithErrorContext(const std::string& context, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string what = e.what();
    throw Error(what.rfind(context, 0) == 0 ? what : context + ": " + what);
  }
}

}  // namespace vsrrt
