#pragma once

// Prints a message as YAML-like text, as `ros2 topic echo` does: one `name: value` line per
// field, nested messages indented, sequences as `- value` lines, cut after a limit.
#include <array>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace qavatar_msgs::introspection {

struct PrintOptions {
  size_t field_limit = 16;  // elements shown per sequence or array; 0 shows all
};

// Scalar text: integers in decimal, floats in their shortest round-trip form with a decimal
// point ("1.0", YAML's .nan/.inf), booleans true/false, strings quoted only when YAML needs it.
std::string scalar_text(bool v);
std::string scalar_text(int64_t v);
std::string scalar_text(uint64_t v);
std::string scalar_text(float v);
std::string scalar_text(double v);
std::string scalar_text(const std::string& v);

class FieldWriter;

namespace detail {
template <typename T>
struct IsSequence : std::false_type {};
template <typename T, typename A>
struct IsSequence<std::vector<T, A>> : std::true_type {};
template <typename T, size_t N>
struct IsSequence<std::array<T, N>> : std::true_type {};
}  // namespace detail

// A message type is printable once `void describe(FieldWriter&, const T&)` (found by ADL in
// this namespace) calls field() for each of its fields in IDL order.
class FieldWriter {
 public:
  FieldWriter(std::ostream& out, const PrintOptions& options, int indent = 0)
      : out_(out), options_(options), indent_(indent) {}

  template <typename T>
  void field(const char* name, const T& value) {
    if constexpr (detail::IsSequence<T>::value) {
      sequence(name, value);
    } else if constexpr (is_scalar<T>()) {
      line(name) << " " << text(value) << "\n";
    } else {
      line(name) << "\n";
      FieldWriter nested(out_, options_, indent_ + 2);
      describe(nested, value);
    }
  }

 private:
  template <typename T>
  static constexpr bool is_scalar() {
    return std::is_arithmetic_v<T> || std::is_same_v<T, std::string>;
  }
  template <typename T>
  static std::string text(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      return scalar_text(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      return scalar_text(v);
    } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
      return scalar_text(static_cast<int64_t>(v));
    } else if constexpr (std::is_integral_v<T>) {
      return scalar_text(static_cast<uint64_t>(v));
    } else {
      return scalar_text(v);
    }
  }
  std::ostream& line(const char* name) {
    return out_ << std::string(static_cast<size_t>(indent_), ' ') << name << ":";
  }
  template <typename S>
  void sequence(const char* name, const S& values) {
    using T = std::decay_t<decltype(values[0])>;
    if (values.size() == 0) {
      line(name) << " []\n";
      return;
    }
    line(name) << "\n";
    const std::string pad(static_cast<size_t>(indent_), ' ');
    const size_t n = values.size();
    const size_t shown = options_.field_limit == 0 ? n : std::min(n, options_.field_limit);
    for (size_t i = 0; i < shown; ++i) {
      if constexpr (is_scalar<T>()) {
        out_ << pad << "- " << text(static_cast<T>(values[i])) << "\n";
      } else {
        // A message element: its fields one level in, the first line behind the dash.
        std::ostringstream element;
        FieldWriter nested(element, options_, indent_ + 2);
        describe(nested, values[i]);
        std::string s = element.str();
        s.replace(static_cast<size_t>(indent_), 2, "- ");
        out_ << s;
      }
    }
    if (shown < n) out_ << pad << "- '...'  # " << n << " elements, first " << shown << " shown\n";
  }

  std::ostream& out_;
  const PrintOptions& options_;
  int indent_;
};

}  // namespace qavatar_msgs::introspection
