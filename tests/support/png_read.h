// PNG files read back with libpng's simplified API, for the tests of the PNG writer and of render.
#pragma once
#include <png.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ff::test {

struct PngImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;  // 3 bytes a pixel, row-major from the top row
    std::string error;         // libpng's message where the file could not be read
    const uint8_t* at(int x, int y) const { return rgb.data() + (size_t(y) * size_t(width) + size_t(x)) * 3; }
};

inline PngImage readPng(const std::string& path) {
    PngImage out;
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str())) {
        out.error = image.message;
        return out;
    }
    image.format = PNG_FORMAT_RGB;
    out.rgb.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
        out.error = image.message;
        return out;
    }
    out.width = int(image.width);
    out.height = int(image.height);
    return out;
}

}  // namespace ff::test
