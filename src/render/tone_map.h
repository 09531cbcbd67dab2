// From linear values to the 8-bit sRGB a PNG holds: an exposure (a factor on the linear values), a tone
// map that takes them into [0, 1], and the sRGB transfer function (IEC 61966-2-1). Luminance is Rec. 709's
// (render/materials.h).
#pragma once
#include <cstdint>
#include <vector>

#include "render/shading.h"

namespace ff {

enum class ToneMap {
    Clamp,     // linear, values above 1 clipped (the light is white, the room as exposed)
    Reinhard,  // Reinhard, Stark, Shirley & Ferwerda 2002, global operator on the luminance with the
               // image's brightest pixel as its white point: nothing clips, highlights compress
};

// The exposure at which the 95th percentile of the luminance of the pixels that see the scene (each
// divided by its coverage, so edges count as the surface they show) becomes kExposureKey: bright walls
// near white, the light (a few per cent of the pixels) above it. 1 for an image that sees nothing bright.
inline constexpr double kExposurePercentile = 0.95;
inline constexpr double kExposureKey = 0.85;
double autoExposure(const LinearImage& image);

struct DisplayImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;  // 3 bytes a pixel, row-major from the top row, sRGB
};

double srgbEncode(double linear);  // [0, 1] -> [0, 1]

// exposure · value, tone mapped, sRGB encoded, rounded to 8 bits.
DisplayImage displayImage(const LinearImage& image, double exposure, ToneMap toneMap);

// How two images of the same camera differ, per pixel the largest channel of exposure · |a − b|.
struct ImageDifference {
    double max = 0.0, rms = 0.0, p99 = 0.0;  // over the pixels that either image sees
    size_t pixels = 0;
};
ImageDifference imageDifference(const LinearImage& a, const LinearImage& b, double exposure);

// The picture of exposure · |a − b| per channel times gain, clipped to 1 and sRGB encoded (black: equal).
DisplayImage differenceImage(const LinearImage& a, const LinearImage& b, double exposure, double gain);

}  // namespace ff
