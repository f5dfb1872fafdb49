#pragma once

// A small PNG encoder (RGB, 8 bit): "Up"-filtered scanlines, deflate with fixed Huffman codes
// and greedy LZ77 matching, zlib framing. Written here to avoid a new library dependency.
#include <cstdint>
#include <string>
#include <vector>

namespace qavatar_sim {

// rgb: [height][width][3], top row first. Returns false when the file cannot be written.
bool write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

// zlib stream (RFC 1950/1951) of `data`; exposed for tests.
std::vector<uint8_t> zlib_compress(const std::vector<uint8_t>& data);

}  // namespace qavatar_sim
