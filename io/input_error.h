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
    return printable(s.append(": ").append(message));
  }

  // A binary file's bytes quoted in a message: control bytes and bytes that are not UTF-8
  // become \xHH, and the message stops at 400 characters.
  static std::string printable(const std::string& text) {
    std::string out;
    const auto* b = reinterpret_cast<const unsigned char*>(text.data());
    for (size_t i = 0; i < text.size() && out.size() < 400; ++i) {
      const unsigned char c = b[i];
      const int continuation = c >= 0xc2 && c < 0xe0 ? 1 : c >= 0xe0 && c < 0xf0 ? 2 : c >= 0xf0 && c < 0xf5 ? 3 : 0;
      if (c >= 0x80 && continuation > 0 && i + continuation < text.size()) {
        bool valid = true;
        for (int k = 1; k <= continuation; ++k) valid = valid && (b[i + k] & 0xc0) == 0x80;
        if (valid) {
          out.append(text, i, continuation + 1);
          i += continuation;
          continue;
        }
      }
      if ((c >= 0x20 && c < 0x7f) || c == '\n') {
        out.push_back(static_cast<char>(c));
      } else {
        const char* hex = "0123456789abcdef";
        out.append("\\x").push_back(hex[c >> 4]);
        out.push_back(hex[c & 15]);
      }
    }
    if (out.size() >= 400) out.append("...");
    return out;
  }
};

}  // namespace hrad
