#include "hycol/c_text.hpp"

#include <cctype>
#include <cstdio>

namespace hycol {

std::string upper(const std::string& s) {
  std::string u = s;
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

std::string comment_text(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '*' && i + 1 < s.size() && s[i + 1] == '/') out += "* ";
    else if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') out += "/ ";
    else if (c < 0x20 || c == 0x7F) out += '?';
    else out += static_cast<char>(c);
  }
  return out;
}

std::string c_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\' || c == '?') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\%03o", c);
      out += buffer;
    }
  }
  return out + "\"";
}

std::string hex32(std::uint32_t v) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%08Xu", static_cast<unsigned>(v));
  return buffer;
}

}  // namespace hycol
