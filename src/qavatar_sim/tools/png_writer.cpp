#include "png_writer.hpp"

#include <png.h>

#include <stdexcept>

#include "qavatar_core/io/atomic_file.hpp"

namespace qavatar_sim {

void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * height * 3) {
    throw std::invalid_argument("write_png " + path + ": " + std::to_string(rgb.size()) +
                                " bytes for a " + std::to_string(width) + "x" +
                                std::to_string(height) + " RGB image");
  }
  // libpng's simplified API: it reports errors in image.message instead of longjmp-ing
  // through C++ frames.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  std::string bytes(PNG_IMAGE_PNG_SIZE_MAX(image), '\0');
  png_alloc_size_t size = bytes.size();
  if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, rgb.data(), 0, nullptr)) {
    const std::string reason = image.message;
    png_image_free(&image);
    throw std::runtime_error("cannot encode " + path + ": " + reason);
  }
  bytes.resize(size);
  qavatar_core::write_file_atomically(path, bytes);
}

}  // namespace qavatar_sim
