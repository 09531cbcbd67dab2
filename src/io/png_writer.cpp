#include "io/png_writer.h"

#include <png.h>

#include <vector>

#include "core/error.h"
#include "io/scene_loader.h"

namespace ff {

void writePng(const std::string& path, int width, int height, std::span<const uint8_t> rgb) {
    FF_CHECK(width, >, 0);
    FF_CHECK(height, >, 0);
    FF_CHECK(rgb.size(), ==, size_t(width) * size_t(height) * 3);
    // libpng's simplified API: it reports errors in image.message, not by longjmp, and marks 8-bit
    // colour as sRGB.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = PNG_FORMAT_RGB;
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr))
        throw InputError(path, 0, std::string("libpng: ") + image.message);
    std::vector<char> bytes(size);
    if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, rgb.data(), 0, nullptr))
        throw InputError(path, 0, std::string("libpng: ") + image.message);
    writeFileAtomically(path, std::string(bytes.data(), size));
}

const char* libpngVersion() { return PNG_LIBPNG_VER_STRING; }

}  // namespace ff
