#include "src/rendering/png_writer.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "src/io/files.h"

namespace taskff {

void WritePngBottomUp(const std::string& path, const unsigned char* rgb, int width, int height,
                      const PngOptions& options) {
  const std::string tmp = path + ".tmp";
  std::FILE* file = OpenNewFile(tmp, path);  // never through a link planted under its name
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    std::remove(tmp.c_str());
    throw std::runtime_error("libpng failed writing '" + path + "'");
  }
  png_init_io(png, file);
  png_set_compression_level(png, options.compression);
  if (options.filter_sub) png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = height - 1; row >= 0; --row) {  // OpenGL's bottom row last
    png_write_row(png, rgb + static_cast<std::size_t>(row) * width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool failed = std::fclose(file) != 0;
  if (failed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  }
}

std::vector<unsigned char> ReadPng(const std::string& path, int* width, int* height) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error("cannot read '" + path + "'");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(file);
    throw std::runtime_error("libpng failed reading '" + path + "'");
  }
  png_init_io(png, file);
  png_read_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  if (png_get_color_type(png, info) != PNG_COLOR_TYPE_RGB || png_get_bit_depth(png, info) != 8) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(file);
    throw std::runtime_error("'" + path + "' is not an RGB8 PNG");
  }
  std::vector<unsigned char> rgb(static_cast<std::size_t>(*width) * *height * 3);
  for (int row = 0; row < *height; ++row)
    png_read_row(png, rgb.data() + static_cast<std::size_t>(row) * *width * 3, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(file);
  return rgb;
}

}  // namespace taskff
