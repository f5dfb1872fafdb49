#include "png_writer.hpp"

#include <array>
#include <cstdio>

namespace qavatar_sim {
namespace {

class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>* out) : out_(out) {}
  // `count` bits of `value`, least significant first (deflate's order for data and extras).
  void bits(uint32_t value, int count) {
    for (int i = 0; i < count; ++i) {
      acc_ |= ((value >> i) & 1u) << n_;
      if (++n_ == 8) flush_byte();
    }
  }
  // A Huffman code, most significant bit first.
  void code(uint32_t code, int length) {
    for (int i = length - 1; i >= 0; --i) bits((code >> i) & 1u, 1);
  }
  void finish() {
    if (n_ > 0) flush_byte();
  }

 private:
  void flush_byte() {
    out_->push_back(static_cast<uint8_t>(acc_));
    acc_ = 0;
    n_ = 0;
  }
  std::vector<uint8_t>* out_;
  uint32_t acc_ = 0;
  int n_ = 0;
};

constexpr std::array<int, 29> kLengthBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                             31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<int, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                              2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::array<int, 30> kDistBase = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
                                           33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
                                           1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<int, 30> kDistExtra = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6,
                                            6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

void literal_or_length(BitWriter& w, int symbol) {  // fixed Huffman literal/length alphabet
  if (symbol < 144) w.code(0x30 + symbol, 8);
  else if (symbol < 256) w.code(0x190 + symbol - 144, 9);
  else if (symbol < 280) w.code(symbol - 256, 7);
  else w.code(0xC0 + symbol - 280, 8);
}

void match(BitWriter& w, int length, int distance) {
  int li = 28;
  while (kLengthBase[li] > length) --li;
  literal_or_length(w, 257 + li);
  w.bits(length - kLengthBase[li], kLengthExtra[li]);
  int di = 29;
  while (kDistBase[di] > distance) --di;
  w.code(di, 5);
  w.bits(distance - kDistBase[di], kDistExtra[di]);
}

uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void put32(std::vector<uint8_t>* out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<uint8_t>(v >> s));
}

void chunk(std::vector<uint8_t>* png, const char* type, const std::vector<uint8_t>& data) {
  put32(png, static_cast<uint32_t>(data.size()));
  std::vector<uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png->insert(png->end(), body.begin(), body.end());
  put32(png, crc32(body.data(), body.size()));
}

}  // namespace

std::vector<uint8_t> zlib_compress(const std::vector<uint8_t>& data) {
  constexpr int kWindow = 32768, kMaxMatch = 258, kHashBits = 15, kChain = 16;
  std::vector<uint8_t> out = {0x78, 0x01};
  BitWriter w(&out);
  w.bits(1, 1);  // final block
  w.bits(1, 2);  // fixed Huffman codes
  std::vector<int> head(1 << kHashBits, -1), prev(data.size(), -1);
  auto hash = [&](size_t i) {
    return ((data[i] << 10) ^ (data[i + 1] << 5) ^ data[i + 2]) & ((1 << kHashBits) - 1);
  };
  size_t i = 0;
  const size_t n = data.size();
  auto insert = [&](size_t p) {
    if (p + 2 < n) {
      const int h = hash(p);
      prev[p] = head[h];
      head[h] = static_cast<int>(p);
    }
  };
  while (i < n) {
    int best_len = 0, best_dist = 0;
    if (i + 2 < n) {
      int cand = head[hash(i)];
      for (int c = 0; c < kChain && cand >= 0 && static_cast<int>(i) - cand <= kWindow; ++c, cand = prev[cand]) {
        int len = 0;
        const int max_len = static_cast<int>(std::min<size_t>(kMaxMatch, n - i));
        while (len < max_len && data[cand + len] == data[i + len]) ++len;
        if (len > best_len) {
          best_len = len;
          best_dist = static_cast<int>(i) - cand;
          if (len == max_len) break;
        }
      }
    }
    if (best_len >= 3) {
      match(w, best_len, best_dist);
      for (int k = 0; k < best_len; ++k) insert(i + k);
      i += best_len;
    } else {
      literal_or_length(w, data[i]);
      insert(i);
      ++i;
    }
  }
  literal_or_length(w, 256);  // end of block
  w.finish();
  uint32_t a = 1, b = 0;  // Adler-32
  for (uint8_t v : data) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  put32(&out, (b << 16) | a);
  return out;
}

bool write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  const size_t row = static_cast<size_t>(width) * 3;
  std::vector<uint8_t> raw;
  raw.reserve((row + 1) * height);
  for (int y = 0; y < height; ++y) {
    raw.push_back(2);  // filter "Up"
    const uint8_t* cur = rgb.data() + y * row;
    for (size_t x = 0; x < row; ++x) raw.push_back(static_cast<uint8_t>(cur[x] - (y > 0 ? cur[x - row] : 0)));
  }
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  put32(&ihdr, static_cast<uint32_t>(width));
  put32(&ihdr, static_cast<uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bit, RGB, deflate, adaptive filters, no interlace
  chunk(&png, "IHDR", ihdr);
  chunk(&png, "IDAT", zlib_compress(raw));
  chunk(&png, "IEND", {});
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(png.data(), 1, png.size(), f) == png.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace qavatar_sim
