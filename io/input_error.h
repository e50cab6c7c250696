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
      if (const size_t n = utf8_sequence(text, i)) {
        out.append(text, i, n);
        i += n - 1;
      } else if (plain(b[i])) {
        out.push_back(text[i]);
      } else {
        const char* hex = "0123456789abcdef";
        out.append("\\x").push_back(hex[b[i] >> 4]);
        out.push_back(hex[b[i] & 15]);
      }
    }
    if (out.size() >= 400) out.append("...");
    return out;
  }

  // Whether printable() would leave every byte of text as it is (the length aside).
  static bool printable_as_is(const std::string& text) {
    for (size_t i = 0; i < text.size(); ++i) {
      if (const size_t n = utf8_sequence(text, i))
        i += n - 1;
      else if (!plain(static_cast<unsigned char>(text[i])))
        return false;
    }
    return true;
  }

 private:
  static bool plain(unsigned char c) { return (c >= 0x20 && c < 0x7f) || c == '\n'; }

  // The length of the multi-byte UTF-8 sequence that starts at text[i], or 0 if none does.
  static size_t utf8_sequence(const std::string& text, size_t i) {
    const auto* b = reinterpret_cast<const unsigned char*>(text.data());
    const unsigned char c = b[i];
    const size_t continuation = c >= 0xc2 && c < 0xe0 ? 1 : c >= 0xe0 && c < 0xf0 ? 2 : c >= 0xf0 && c < 0xf5 ? 3 : 0;
    if (continuation == 0 || i + continuation >= text.size()) return 0;
    for (size_t k = 1; k <= continuation; ++k)
      if ((b[i + k] & 0xc0) != 0x80) return 0;
    return continuation + 1;
  }
};

}  // namespace hrad
