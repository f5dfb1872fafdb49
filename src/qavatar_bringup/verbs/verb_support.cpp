#include "verb_support.hpp"

#include <iostream>
#include <sstream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_msgs/errors.hpp"

namespace qavatar_bringup {

bool parse_verb_args(qavatar_msgs::Parameters& params, const std::vector<Flag>& flags, int argc,
                     const char* const* argv) {
  // Translate into the runtime's own grammar: files first, then overrides in order.
  std::vector<std::string> args = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--config") {
      if (i + 1 >= argc) throw qavatar_msgs::ConfigError("--config needs a file");
      args.push_back("--params-file");
      args.push_back(argv[++i]);
      continue;
    }
    bool matched = false;
    for (const auto& f : flags) {
      if (arg != f.name) continue;
      matched = true;
      if (f.takes_value) {
        if (i + 1 >= argc) throw qavatar_msgs::ConfigError(f.name + " needs a value");
        args.push_back("-p");
        args.push_back(f.parameter + ":=" + argv[++i]);
      } else {
        args.push_back("-p");
        args.push_back(f.parameter + ":=true");
      }
    }
    if (!matched) args.push_back(arg);
  }
  std::vector<const char*> c_args;
  for (const auto& a : args) c_args.push_back(a.c_str());
  return params.parse_command_line(static_cast<int>(c_args.size()), c_args.data());
}

std::string flags_help(const std::vector<Flag>& flags) {
  std::ostringstream out;
  out << "  --config F              ROS 2 params file ("
      << "section named after the verb, or /**)\n";
  for (const auto& f : flags) {
    std::string left = f.name + (f.takes_value ? " V" : "");
    left.resize(24, ' ');
    out << "  " << left << f.help << " (= -p " << f.parameter << ":=...)\n";
  }
  out << "  -p name:=value          override any parameter below\n";
  return out.str();
}

void report_blas(const std::string& program) {
  const std::string backend = qavatar_core::blas_backend();
  std::cerr << program << ": blas: " << backend << " (" << qavatar_core::blas_library_path()
            << ")\n";
  if (backend == "reference" || backend == "none") {
    std::cerr << program << ": warning: LibTorch is using the reference BLAS: training will be "
              << "~15x slower. Install libopenblas0-pthread (scripts/install-deps).\n";
  }
}

}  // namespace qavatar_bringup
