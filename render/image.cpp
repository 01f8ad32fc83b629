#include "render/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <cstring>

#include "cagelab/io/atomic_write.h"
#include "render/gl.h"

namespace cagelab::render {

namespace {
void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::string*>(context);
  out->append(static_cast<const char*>(data), static_cast<size_t>(size));
}
}  // namespace

Status write_png(const std::string& path, const Image& image) {
  if (image.empty() || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    return Status::error(path + ": nothing to write (empty image)");
  std::string bytes;
  if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    return Status::error(path + ": PNG encoding failed");
  return write_file_atomically(path, bytes);
}

Status read_png(const std::string& path, Image& out) {
  int w = 0, h = 0, n = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (!data) return Status::error(path + ": cannot read the image (" + std::string(stbi_failure_reason()) + ")");
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(data, data + static_cast<size_t>(w) * h * 4);
  stbi_image_free(data);
  out = std::move(img);
  return Status::success();
}

Image read_pixels(int x, int y, int width, int height) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(static_cast<size_t>(width) * height * 4);
  std::vector<std::uint8_t> raw(img.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  const size_t row = static_cast<size_t>(width) * 4;
  for (int r = 0; r < height; ++r)
    std::memcpy(&img.rgba[static_cast<size_t>(r) * row], &raw[static_cast<size_t>(height - 1 - r) * row], row);
  return img;
}

}  // namespace cagelab::render
