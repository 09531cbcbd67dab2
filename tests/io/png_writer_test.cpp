// The PNG writer (io/png_writer.h) read back by libpng: size and every byte, the sRGB chunk, and a path
// that cannot be written.
#include "io/png_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "support/png_read.h"
#include "support/test_support.h"

namespace ff {
namespace {

TEST(PngWriterTest, ReadsBackEveryByte) {
    const std::string dir = test::makeTempDir("ff-png");
    const int width = 37, height = 11;  // odd sizes: no row padding assumed
    std::vector<uint8_t> rgb;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) rgb.push_back(uint8_t((x * 7 + y * 13 + c * 101) % 256));
    const std::string path = dir + "/image.png";
    writePng(path, width, height, rgb);
    const test::PngImage image = test::readPng(path);
    ASSERT_TRUE(image.error.empty()) << image.error;
    EXPECT_EQ(image.width, width);
    EXPECT_EQ(image.height, height);
    EXPECT_EQ(image.rgb, rgb);
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    EXPECT_NE(bytes.str().find("sRGB"), std::string::npos) << "no sRGB chunk";
    std::filesystem::remove_all(dir);
}

TEST(PngWriterTest, AnUnwritablePathIsAnInputError) {
    const std::vector<uint8_t> rgb(3, 0);
    try {
        writePng("/nonexistent-dir/x.png", 1, 1, rgb);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "/nonexistent-dir/x.png");
        EXPECT_NE(e.message().find("cannot write"), std::string::npos) << e.message();
    }
}

}  // namespace
}  // namespace ff
