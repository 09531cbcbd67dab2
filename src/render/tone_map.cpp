#include "render/tone_map.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ff {
namespace {

uint8_t byte(double v) {
    return uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
}

// The smallest value that at least the fraction q of the values do not exceed (nearest rank); 0 for none.
double percentile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    const size_t rank = size_t(std::ceil(q * double(values.size())));
    const size_t k = std::min(values.size() - 1, rank > 0 ? rank - 1 : 0);
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return values[k];
}

void checkSameSize(const LinearImage& a, const LinearImage& b) {
    FF_CHECK(a.width, ==, b.width);
    FF_CHECK(a.height, ==, b.height);
}

}  // namespace

double autoExposure(const LinearImage& image) {
    std::vector<double> seen;
    for (size_t k = 0; k < image.pixels.size(); ++k)
        if (image.coverage[k] > 0.0f) seen.push_back(luminance(image.pixels[k]) / double(image.coverage[k]));
    const double level = percentile(std::move(seen), kExposurePercentile);
    return level > 0.0 ? kExposureKey / level : 1.0;
}

double srgbEncode(double linear) {
    const double c = std::clamp(linear, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

DisplayImage displayImage(const LinearImage& image, double exposure, ToneMap toneMap) {
    DisplayImage out;
    out.width = image.width;
    out.height = image.height;
    out.rgb.reserve(image.pixels.size() * 3);
    double white = 0.0;
    for (const Rgb& c : image.pixels) white = std::max(white, exposure * luminance(c));
    for (const Rgb& c : image.pixels) {
        Rgb v = exposure * c;
        if (toneMap == ToneMap::Reinhard && white > 0.0) {
            const double l = luminance(v);
            if (l > 0.0) v *= (1.0 + l / (white * white)) / (1.0 + l);
        }
        for (int k = 0; k < 3; ++k) out.rgb.push_back(byte(srgbEncode(v[k])));
    }
    return out;
}

ImageDifference imageDifference(const LinearImage& a, const LinearImage& b, double exposure) {
    checkSameSize(a, b);
    ImageDifference d;
    std::vector<double> values;
    double sumSquares = 0.0;
    for (size_t k = 0; k < a.pixels.size(); ++k) {
        if (a.coverage[k] == 0.0f && b.coverage[k] == 0.0f) continue;
        const Rgb delta = exposure * glm::abs(a.pixels[k] - b.pixels[k]);
        const double v = std::max({delta.r, delta.g, delta.b});
        d.max = std::max(d.max, v);
        sumSquares += v * v;
        values.push_back(v);
    }
    d.pixels = values.size();
    d.rms = d.pixels ? std::sqrt(sumSquares / double(d.pixels)) : 0.0;
    d.p99 = percentile(std::move(values), 0.99);
    return d;
}

DisplayImage differenceImage(const LinearImage& a, const LinearImage& b, double exposure, double gain) {
    checkSameSize(a, b);
    DisplayImage out;
    out.width = a.width;
    out.height = a.height;
    out.rgb.reserve(a.pixels.size() * 3);
    for (size_t k = 0; k < a.pixels.size(); ++k) {
        const Rgb delta = gain * exposure * glm::abs(a.pixels[k] - b.pixels[k]);
        for (int c = 0; c < 3; ++c) out.rgb.push_back(byte(srgbEncode(delta[c])));
    }
    return out;
}

}  // namespace ff
