#include "qavatar_msgs/errors.hpp"

#include <iostream>

namespace qavatar_msgs {

int guarded_main(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    std::cerr << program << ": error: " << e.what() << std::endl;
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << std::endl;
    return kExitFailure;
  }
}

}  // namespace qavatar_msgs
