#include "qavatar_msgs/introspection/field_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace qavatar_msgs::introspection {

namespace {

template <typename F>
std::string float_text(F v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  // Shortest text that reads back as the same value (a float stays a float: 0.1f is "0.1").
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// Whether YAML would read `s` as something other than this plain string.
bool needs_quotes(const std::string& s) {
  if (s.empty() || s.front() == ' ' || s.back() == ' ') return true;
  if (std::strchr("-?:,[]{}#&*!|>'\"%@`", s.front()) != nullptr) return true;
  if (s.find(": ") != std::string::npos || s.find(" #") != std::string::npos) return true;
  for (const char* word : {"true", "false", "null", "yes", "no", "on", "off", "~"}) {
    if (s == word) return true;
  }
  if (std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '.') return true;
  return false;
}

}  // namespace

std::string scalar_text(bool v) { return v ? "true" : "false"; }
std::string scalar_text(int64_t v) { return std::to_string(v); }
std::string scalar_text(uint64_t v) { return std::to_string(v); }
std::string scalar_text(float v) { return float_text(v); }
std::string scalar_text(double v) { return float_text(v); }

std::string scalar_text(const std::string& v) {
  bool control = false;
  for (char c : v) control = control || static_cast<unsigned char>(c) < 0x20;
  if (control) {
    // Double quotes: the only YAML style with escapes.
    std::string out = "\"";
    for (char c : v) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (u < 0x20) {
        static const char* hex = "0123456789abcdef";
        out += "\\x";
        out += hex[u >> 4];
        out += hex[u & 15];
      } else {
        out += c;
      }
    }
    return out + "\"";
  }
  if (!needs_quotes(v)) return v;
  std::string out = "'";
  for (char c : v) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace qavatar_msgs::introspection
