#pragma once

// PNG files of rendered frames (RGB, 8 bit), encoded by libpng and written atomically.
#include <cstdint>
#include <string>
#include <vector>

namespace qavatar_sim {

// rgb: [height][width][3], top row first. Replaces `path` atomically (temp file, fsync,
// rename), so a reader never sees half an image. Throws std::runtime_error naming the path.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace qavatar_sim
