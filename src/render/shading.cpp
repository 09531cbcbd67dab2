#include "render/shading.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "core/error.h"

namespace ff {
namespace {

double sceneExtent(const Scene& scene) {
    Vec3 lo = scene.vertices.empty() ? Vec3{0.0} : scene.vertices[0], hi = lo;
    for (const Vec3& v : scene.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    return std::max(length(hi - lo), 1e-300);
}

}  // namespace

std::vector<std::vector<Rgb>> vertexRadiosity(const Scene& scene, std::span<const Rgb> radiosity) {
    FF_CHECK(radiosity.size(), ==, scene.patches.size());
    const double quantum = 1e-9 * sceneExtent(scene);
    const double minCos = std::cos(kSmoothingAngle * std::numbers::pi / 180.0);
    // Every patch corner by position.
    std::map<std::array<long long, 3>, std::vector<size_t>> byPosition;
    const auto key = [&](const Vec3& p) {
        return std::array<long long, 3>{std::llround(p.x / quantum), std::llround(p.y / quantum),
                                        std::llround(p.z / quantum)};
    };
    for (size_t i = 0; i < scene.patches.size(); ++i)
        for (const Vec3& v : scene.patches[i].vertices) byPosition[key(v)].push_back(i);
    std::vector<std::vector<Rgb>> corners(scene.patches.size());
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& p = scene.patches[i];
        for (const Vec3& v : p.vertices) {
            Rgb sum{0.0};
            double area = 0.0;
            for (const size_t j : byPosition[key(v)]) {
                const Patch& q = scene.patches[j];
                if (q.surface != p.surface || dot(q.normal, p.normal) < minCos) continue;
                sum += q.area * radiosity[j];
                area += q.area;
            }
            corners[i].push_back(area > 0.0 ? sum / area : radiosity[i]);
        }
    }
    return corners;
}

void meanValueWeights(std::span<const Vec3> polygon, const Vec3& normal, const Vec3& point,
                      std::vector<double>& weights) {
    const size_t n = polygon.size();
    weights.assign(n, 0.0);
    double extent = 0.0;
    for (const Vec3& v : polygon) extent = std::max(extent, length(v - polygon[0]));
    const double tolerance = 1e-12 * std::max(extent, 1e-300);
    // Scratch kept between calls: the shading calls this once per sample.
    thread_local std::vector<Vec3> s;
    thread_local std::vector<double> tanHalf;
    s.resize(n);
    tanHalf.resize(n);
    for (size_t k = 0; k < n; ++k) {
        s[k] = polygon[k] - point;
        if (length(s[k]) <= tolerance) {  // on a vertex
            weights[k] = 1.0;
            return;
        }
    }
    // tan(α_k / 2) of the angle at the point between vertices k and k+1: sin α / (1 + cos α).
    for (size_t k = 0; k < n; ++k) {
        const Vec3 &a = s[k], &b = s[(k + 1) % n];
        const double ra = length(a), rb = length(b);
        const double sine = dot(normal, cross(a, b)), cosine = dot(a, b);
        if (std::abs(sine) <= tolerance * std::max(ra, rb) && cosine < 0.0) {
            // On the edge k, k+1: linear along it, the others 0.
            weights[k] = rb / (ra + rb);
            weights[(k + 1) % n] = ra / (ra + rb);
            return;
        }
        tanHalf[k] = sine / (ra * rb + cosine);
    }
    double total = 0.0;
    for (size_t k = 0; k < n; ++k) {
        weights[k] = (tanHalf[(k + n - 1) % n] + tanHalf[k]) / length(s[k]);
        total += weights[k];
    }
    for (double& w : weights) w /= total;
}

LinearImage shadeImage(const Scene& scene, const CameraFrame& camera, const SampleBuffer& samples,
                       std::span<const Rgb> radiosity, const std::vector<std::vector<Rgb>>& corners) {
    FF_CHECK(radiosity.size(), ==, scene.patches.size());
    const bool smooth = !corners.empty();
    if (smooth) FF_CHECK(corners.size(), ==, scene.patches.size());
    const int s = samples.perPixel;
    LinearImage image;
    image.width = samples.width / s;
    image.height = samples.height / s;
    image.pixels.assign(size_t(image.width) * size_t(image.height), Rgb{0.0});
    image.coverage.assign(image.pixels.size(), 0.0f);
    std::vector<double> weights;
    for (int y = 0; y < samples.height; ++y) {
        for (int x = 0; x < samples.width; ++x) {
            const int32_t id = samples.at(x, y);
            if (id == SampleBuffer::kNoPatch) continue;
            Rgb value = radiosity[size_t(id)];
            if (smooth) {
                const Patch& p = scene.patches[size_t(id)];
                const Vec3 d = camera.direction((x + 0.5) / s, (y + 0.5) / s);
                const double t = dot(p.normal, p.vertices[0] - camera.eye) / dot(p.normal, d);
                meanValueWeights(p.vertices, p.normal, camera.eye + t * d, weights);
                value = Rgb{0.0};
                for (size_t k = 0; k < weights.size(); ++k) value += weights[k] * corners[size_t(id)][k];
                // A sample just outside its patch (the rasterizer's edge tolerance) extrapolates a little.
                value = glm::max(value, Rgb{0.0});
            }
            const size_t pixel = size_t(y / s) * size_t(image.width) + size_t(x / s);
            image.pixels[pixel] += value;
            image.coverage[pixel] += 1.0f;
        }
    }
    const double perPixel = double(s) * double(s);
    for (size_t k = 0; k < image.pixels.size(); ++k) {
        image.pixels[k] /= perPixel;
        image.coverage[k] = float(image.coverage[k] / perPixel);
    }
    return image;
}

}  // namespace ff
