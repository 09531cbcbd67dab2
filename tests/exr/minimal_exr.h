// A minimal OpenEXR writer for negative tests: uncompressed scanline images with any channels and no
// formfactor attributes, i.e. the "foreign" files a user might hand to `reduce`. Written byte by byte
// from the file-layout document (openexr.com, "OpenEXR File Layout") so that the tests include no
// OpenEXR header; `exrheader` accepts its output (checked in exr_io_test).
#pragma once
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace ff::test {

struct MinimalExrChannel {
    std::string name;              // channels must be given in alphabetical order
    int pixelType;                 // 0 UINT, 1 HALF, 2 FLOAT (4-byte values only here: UINT or FLOAT)
    std::vector<uint32_t> values;  // width × height, row 0 at the top; FLOAT as their bit patterns
};

inline void writeMinimalExr(const std::string& path, int width, int height,
                            const std::vector<MinimalExrChannel>& channels) {
    std::string b;
    const auto i32 = [&](int32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };  // little-endian host
    const auto u32 = [&](uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
    const auto u64 = [&](uint64_t v) { b.append(reinterpret_cast<const char*>(&v), 8); };
    const auto f32 = [&](float v) { b.append(reinterpret_cast<const char*>(&v), 4); };
    const auto attribute = [&](const char* name, const char* type, int32_t size) {
        b.append(name).push_back('\0');
        b.append(type).push_back('\0');
        i32(size);
    };
    const auto box = [&] {
        i32(0);
        i32(0);
        i32(width - 1);
        i32(height - 1);
    };
    b.append("\x76\x2f\x31\x01", 4);
    i32(2);  // version 2, single-part scanline
    int32_t chlistSize = 1;
    for (const auto& c : channels) chlistSize += int32_t(c.name.size()) + 1 + 16;
    attribute("channels", "chlist", chlistSize);
    for (const auto& c : channels) {
        b.append(c.name).push_back('\0');
        i32(c.pixelType);
        b.append(4, '\0');  // pLinear, reserved
        i32(1);             // x sampling
        i32(1);             // y sampling
    }
    b.push_back('\0');
    attribute("compression", "compression", 1);
    b.push_back('\0');  // NO_COMPRESSION
    attribute("dataWindow", "box2i", 16);
    box();
    attribute("displayWindow", "box2i", 16);
    box();
    attribute("lineOrder", "lineOrder", 1);
    b.push_back('\0');  // INCREASING_Y
    attribute("pixelAspectRatio", "float", 4);
    f32(1.0f);
    attribute("screenWindowCenter", "v2f", 8);
    f32(0.0f);
    f32(0.0f);
    attribute("screenWindowWidth", "float", 4);
    f32(1.0f);
    b.push_back('\0');  // end of header
    const int32_t lineBytes = int32_t(channels.size()) * 4 * width;
    const uint64_t tableEnd = b.size() + 8 * uint64_t(height);
    for (int y = 0; y < height; ++y) u64(tableEnd + uint64_t(y) * uint64_t(8 + lineBytes));
    for (int y = 0; y < height; ++y) {
        i32(y);
        i32(lineBytes);
        for (const auto& c : channels)
            for (int x = 0; x < width; ++x) u32(c.values[size_t(y) * size_t(width) + size_t(x)]);
    }
    std::ofstream(path, std::ios::binary) << b;
}

}  // namespace ff::test
