// Exposure, tone maps and the sRGB encoding (render/tone_map.h); the difference of two images.
#include "render/tone_map.h"

#include <gtest/gtest.h>

namespace ff {
namespace {

LinearImage gradient(int n) {
    LinearImage image;
    image.width = n;
    image.height = 1;
    for (int k = 0; k < n; ++k) {
        image.pixels.push_back(Rgb{double(k + 1)});
        image.coverage.push_back(1.0f);
    }
    return image;
}

TEST(ToneMapTest, SrgbEncodingAtItsDefiningPoints) {
    EXPECT_EQ(srgbEncode(0.0), 0.0);
    EXPECT_NEAR(srgbEncode(1.0), 1.0, 1e-15);
    EXPECT_NEAR(srgbEncode(0.0031308), 12.92 * 0.0031308, 1e-15);  // the linear segment's end
    EXPECT_NEAR(srgbEncode(0.5), 0.7353569830524495, 1e-15);        // 1.055 · 0.5^(1/2.4) − 0.055
    EXPECT_NEAR(srgbEncode(2.0), 1.0, 1e-15);  // clipped to 1 first
    EXPECT_EQ(srgbEncode(-1.0), 0.0);
}

TEST(ToneMapTest, AutoExposurePutsThe95thPercentileAtTheKey) {
    LinearImage image = gradient(100);  // luminances 1..100 (grey: luminance = value)
    image.pixels.push_back(Rgb{1e6});   // a pixel that sees nothing does not count
    image.coverage.push_back(0.0f);
    image.width = 101;
    EXPECT_NEAR(autoExposure(image), kExposureKey / 95.0, 1e-15);  // the 95th of 100 values
    // Partly covered pixels count as the surface they show.
    LinearImage edge = gradient(100);
    for (size_t k = 0; k < edge.pixels.size(); ++k) {
        edge.pixels[k] *= 0.5;
        edge.coverage[k] = 0.5f;
    }
    EXPECT_NEAR(autoExposure(edge), kExposureKey / 95.0, 1e-15);
    LinearImage dark = gradient(3);
    for (Rgb& p : dark.pixels) p = Rgb{0.0};
    EXPECT_EQ(autoExposure(dark), 1.0);
}

TEST(ToneMapTest, ClampAndReinhard) {
    const LinearImage image = gradient(4);  // 1, 2, 3, 4
    const DisplayImage clamp = displayImage(image, 0.5, ToneMap::Clamp);
    ASSERT_EQ(clamp.rgb.size(), 12u);
    EXPECT_EQ(clamp.rgb[0], uint8_t(std::lround(255 * srgbEncode(0.5))));
    EXPECT_EQ(clamp.rgb[3], 255);   // exposed 1
    EXPECT_EQ(clamp.rgb[9], 255);   // exposed 2: clipped
    const DisplayImage reinhard = displayImage(image, 0.5, ToneMap::Reinhard);
    EXPECT_EQ(reinhard.rgb[9], 255);  // the brightest pixel is the white point
    // L (1 + L / Lw²) / (1 + L) at L = 0.5, Lw = 2.
    EXPECT_EQ(reinhard.rgb[0], uint8_t(std::lround(255 * srgbEncode(0.5 * (1 + 0.5 / 4) / 1.5))));
    EXPECT_LT(reinhard.rgb[3], reinhard.rgb[6]);  // nothing below the white point clips
}

TEST(ToneMapTest, DifferenceOfTwoImages) {
    const LinearImage a = gradient(100);
    LinearImage b = a;
    b.pixels[10].g += 2.0;  // one pixel's green differs by 2, exposed 0.1: 0.2
    const ImageDifference d = imageDifference(a, b, 0.1);
    EXPECT_NEAR(d.max, 0.2, 1e-15);
    EXPECT_NEAR(d.rms, 0.2 / 10.0, 1e-15);
    EXPECT_EQ(d.p99, 0.0);  // one pixel in 100 differs: the 99th of 100 values is still 0
    EXPECT_EQ(d.pixels, 100u);
    const DisplayImage picture = differenceImage(a, b, 0.1, 5.0);
    EXPECT_EQ(picture.rgb[30], 0);
    EXPECT_EQ(picture.rgb[31], 255);  // 0.2 × 5
    EXPECT_EQ(picture.rgb[32], 0);
}

}  // namespace
}  // namespace ff
