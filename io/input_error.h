#pragma once

#include <stdexcept>
#include <string>

namespace hrad {

// Bad input: the message starts with "file:line: " (or "file: " when no line applies).
struct InputError : std::runtime_error {
  InputError(const std::string& file, int line, const std::string& message)
      : std::runtime_error(locate(file, line, message)) {}

  static std::string locate(const std::string& file, int line, const std::string& message) {
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));
    return s.append(": ").append(message);
  }
};

}  // namespace hrad
