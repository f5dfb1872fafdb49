#pragma once

// Whole-file reads and atomic writes for the keystore's files.
#include <string>

namespace qavatar_msgs::security::detail {

// A file's bytes; ConfigError naming it when it cannot be read.
std::string read_file(const std::string& path);
// Written beside and renamed into place, created with `mode` (a key: 0600).
void write_file(const std::string& path, const std::string& bytes, unsigned mode = 0644);

}  // namespace qavatar_msgs::security::detail
