// 8-bit RGB PNG files (libpng), marked sRGB.
#pragma once
#include <cstdint>
#include <span>
#include <string>

namespace ff {

// rgb: width × height × 3 bytes, row-major from the top row. The file is written whole or not at all
// (io/scene_loader.h writeFileAtomically); InputError naming the path where it cannot be written.
void writePng(const std::string& path, int width, int height, std::span<const uint8_t> rgb);

// libpng's version, for --version.
const char* libpngVersion();

}  // namespace ff
