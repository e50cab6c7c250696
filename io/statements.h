#pragma once
// Line-oriented scene formats (OBJ, MTL, MGF): a file as numbered statements, a keyword and its
// arguments each, with backslash-continued lines joined and comments stripped.

#include <charconv>
#include <istream>
#include <string>
#include <vector>

#include "io/input_error.h"

namespace hrad {

struct Statement {
  std::string keyword;
  std::vector<std::string> args;
  int line = 0;  // where the statement starts
};

// comment: the character that starts a comment. OBJ allows it anywhere on a line; MGF only as
// the first word (its names may contain '#').
template <typename Visit>
void for_each_statement(std::istream& in, char comment, bool comment_anywhere, Visit visit) {
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    const int first = number;
    while (!text.empty() && (text.back() == '\\' || text.back() == '\r')) {
      if (text.back() == '\r') {
        text.pop_back();
        continue;
      }
      std::string more;
      if (!std::getline(in, more)) break;
      ++number;
      text.pop_back();
      text += " " + more;
    }
    if (comment_anywhere) text = text.substr(0, text.find(comment));
    Statement s;
    s.line = first;
    size_t i = 0;
    auto word = [&] {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      const size_t start = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      return text.substr(start, i - start);
    };
    s.keyword = word();
    if (s.keyword.empty() || s.keyword[0] == comment) continue;
    for (std::string w = word(); !w.empty(); w = word()) s.args.push_back(std::move(w));
    visit(s);
  }
}

// Whether token is a whole number in C syntax (a leading '+' allowed); value holds it.
inline bool to_number(const std::string& token, double& value) {
  const char* begin = token.data();
  if (!token.empty() && token[0] == '+') ++begin;  // from_chars takes no plus sign; files do
  auto [end, error] = std::from_chars(begin, token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

inline double parse_number(const std::string& token, const std::string& file, int line) {
  double value = 0;
  if (!to_number(token, value)) throw InputError(file, line, "'" + token + "' is not a number");
  return value;
}

}  // namespace hrad
