// PNG output with libpng: RGB8 rows given bottom-up (as OpenGL reads them) are written
// top-down. The file is written under a temporary name and renamed, so a PNG that exists
// under its final name is complete.
#pragma once

#include <string>
#include <vector>

namespace taskff {

struct PngOptions {
  int compression = 1;     // zlib level 0–9 (1: fast)
  bool filter_sub = true;  // the SUB filter only (fast); false: libpng's adaptive choice
};

/// rgb: width·height·3 bytes, row 0 = the bottom of the image. Throws
/// std::runtime_error naming the file on failure.
void WritePngBottomUp(const std::string& path, const unsigned char* rgb, int width, int height,
                      const PngOptions& options = PngOptions());

/// Reads an RGB8 PNG (for tests): rows top-down. Throws std::runtime_error.
std::vector<unsigned char> ReadPng(const std::string& path, int* width, int* height);

}  // namespace taskff
