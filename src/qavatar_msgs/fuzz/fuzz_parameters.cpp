// libFuzzer target: the ROS 2 params-file loader and the -p override parser. Bad input must end
// in ConfigError (the node exits 2 naming the problem), never in another exception or a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qm = qavatar_msgs;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string path = "/tmp/qavatar_fuzz_params_" + std::to_string(getpid()) + ".yaml";
  qm::Parameters p("fuzz_node");
  p.declare("count", int64_t{1}, "an integer");
  p.declare_range("rate", 0.5, 0.0, 1.0, "a bounded double");
  p.declare_choice("mode", "a", {"a", "b"}, "a choice");
  p.declare("name", std::string("x"), "a string");
  p.declare("list", std::vector<double>{1.0, 2.0}, "a list");
  p.declare("flag", false, "a bool");
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  try {
    p.load_file(path);
  } catch (const qm::ConfigError&) {
  }
  try {
    p.set_override(text.substr(0, text.find('\n')));
  } catch (const qm::ConfigError&) {
  }
  return 0;
}
