#include "sim/image.h"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "sim/atomic_file.h"
#include "sim/error.h"

namespace graspsim::sim {

Image::Image(int width, int height, Rgb8 fill) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
    std::ostringstream s;
    s << "image size should be between 1 and " << kMaxImageSide << " pixels a side (was "
      << width << " x " << height << ")";
    throw InputError(s.str());
  }
  bytes_.resize(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < bytes_.size(); i += 3) {
    bytes_[i] = fill.r;
    bytes_[i + 1] = fill.g;
    bytes_[i + 2] = fill.b;
  }
}

Rgb8 Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    std::ostringstream s;
    s << "pixel outside the image (was (" << x << ", " << y << "), expected within " << width_
      << " x " << height_ << ")";
    throw InputError(s.str());
  }
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  return {bytes_[i], bytes_[i + 1], bytes_[i + 2]};
}

void Image::set(int x, int y, Rgb8 c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  bytes_[i] = c.r;
  bytes_[i + 1] = c.g;
  bytes_[i + 2] = c.b;
}

void Image::blend(int x, int y, Rgb8 c, float alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  alpha = std::clamp(alpha, 0.0f, 1.0f);
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  const auto mix = [alpha](std::uint8_t under, std::uint8_t over) {
    return static_cast<std::uint8_t>(std::lround(under + alpha * (float(over) - float(under))));
  };
  bytes_[i] = mix(bytes_[i], c.r);
  bytes_[i + 1] = mix(bytes_[i + 1], c.g);
  bytes_[i + 2] = mix(bytes_[i + 2], c.b);
}

void Image::FillRect(int x, int y, int w, int h, Rgb8 colour) {
  const int x0 = std::max(x, 0), x1 = std::min(x + w, width_);
  const int y0 = std::max(y, 0), y1 = std::min(y + h, height_);
  for (int yy = y0; yy < y1; ++yy) {
    for (int xx = x0; xx < x1; ++xx) set(xx, yy, colour);
  }
}

void Image::Blit(const Image& src, int x, int y) {
  const int x0 = std::max(x, 0), x1 = std::min(x + src.width(), width_);
  const int y0 = std::max(y, 0), y1 = std::min(y + src.height(), height_);
  if (x0 >= x1) return;
  for (int yy = y0; yy < y1; ++yy) {
    const std::size_t from = 3 * (static_cast<std::size_t>(yy - y) * src.width() + (x0 - x));
    const std::size_t to = 3 * (static_cast<std::size_t>(yy) * width_ + x0);
    std::copy_n(src.bytes_.begin() + from, 3 * (x1 - x0), bytes_.begin() + to);
  }
}

namespace {


}  // namespace

void WritePng(const Image& image, const std::string& path) {
  if (image.empty()) throw InputError(path, 0, "cannot write an empty image (was 0 x 0)");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  // encoded in memory first (size query, then the bytes), written by the one atomic writer
  png_alloc_size_t size = 0;
  const int stride = 3 * image.width();
  bool ok = png_image_write_to_memory(&png, nullptr, &size, 0, image.bytes().data(), stride,
                                      nullptr) != 0;
  std::string bytes(ok ? size : 0, '\0');
  if (ok) {
    ok = png_image_write_to_memory(&png, bytes.data(), &size, 0, image.bytes().data(), stride,
                                   nullptr) != 0;
  }
  const std::string png_message = png.message;
  png_image_free(&png);
  if (!ok) throw InputError(path, 0, "cannot encode PNG (was: " + png_message + ")");
  bytes.resize(size);
  WriteFileAtomically(path, bytes);
}

Image ReadPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(path, 0, "cannot read PNG (was: " + message + ")");
  }
  png.format = PNG_FORMAT_RGB;
  if (png.width == 0 || png.height == 0 || png.width > kMaxImageSide ||
      png.height > kMaxImageSide) {
    std::ostringstream s;
    s << "cannot read PNG (was " << png.width << " x " << png.height << ", expected at most "
      << kMaxImageSide << " pixels a side)";
    png_image_free(&png);
    throw InputError(path, 0, s.str());
  }
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  const png_color white{255, 255, 255};
  if (!png_image_finish_read(&png, &white, image.bytes().data(), 3 * image.width(), nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw InputError(path, 0, "cannot read PNG (was: " + message + ")");
  }
  return image;
}

}  // namespace graspsim::sim
