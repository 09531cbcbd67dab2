#include "render/rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/polygon.h"

namespace ff {
namespace {

// Depths within this relative difference are one plane (coplanar patches): the higher layer wins.
constexpr double kDepthTie = 1e-9;
// Barycentric coordinates down to this count as inside, so that the shared edge of two triangles leaves
// no sample uncovered to rounding.
constexpr double kEdgeTolerance = 1e-12;

struct CameraPoint {
    double x, y, z;  // along right, up, forward
};

struct ScreenPoint {
    double x, y;  // in samples, from the top-left corner
    double w;     // 1 / z: affine in screen space, so it interpolates linearly
};

class ZBuffer {
public:
    ZBuffer(const Scene& scene, SampleBuffer& buffer)
        : scene_(scene), buffer_(buffer), depth_(buffer.patch.size(), 0.0) {}

    void triangle(const std::array<ScreenPoint, 3>& p, int32_t patch) {
        const double area = edge(p[0], p[1], p[2].x, p[2].y);
        if (area == 0.0 || !std::isfinite(area)) return;
        const double minX = std::min({p[0].x, p[1].x, p[2].x}), maxX = std::max({p[0].x, p[1].x, p[2].x});
        const double minY = std::min({p[0].y, p[1].y, p[2].y}), maxY = std::max({p[0].y, p[1].y, p[2].y});
        const int x0 = std::max(0, int(std::ceil(minX - 0.5))),
                  x1 = std::min(buffer_.width - 1, int(std::floor(maxX - 0.5)));
        const int y0 = std::max(0, int(std::ceil(minY - 0.5))),
                  y1 = std::min(buffer_.height - 1, int(std::floor(maxY - 0.5)));
        const int layer = scene_.patches[size_t(patch)].layer;
        for (int y = y0; y <= y1; ++y) {
            const double py = y + 0.5;
            for (int x = x0; x <= x1; ++x) {
                const double px = x + 0.5;
                const double l0 = edge(p[1], p[2], px, py) / area, l1 = edge(p[2], p[0], px, py) / area;
                const double l2 = 1.0 - l0 - l1;
                if (l0 < -kEdgeTolerance || l1 < -kEdgeTolerance || l2 < -kEdgeTolerance) continue;
                const double w = l0 * p[0].w + l1 * p[1].w + l2 * p[2].w;
                const size_t k = size_t(y) * size_t(buffer_.width) + size_t(x);
                const int32_t current = buffer_.patch[k];
                const bool nearer = w > depth_[k] * (1.0 + kDepthTie);
                const bool tieWon = current != SampleBuffer::kNoPatch && w >= depth_[k] * (1.0 - kDepthTie) &&
                                    layer > scene_.patches[size_t(current)].layer;
                if (nearer || tieWon) {
                    depth_[k] = w;
                    buffer_.patch[k] = patch;
                }
            }
        }
    }

private:
    static double edge(const ScreenPoint& a, const ScreenPoint& b, double x, double y) {
        return (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
    }
    const Scene& scene_;
    SampleBuffer& buffer_;
    std::vector<double> depth_;  // 1 / z of the nearest sample so far; 0: nothing
};

// The part of a camera-space polygon in front of the near plane z = zNear (Sutherland–Hodgman).
std::vector<CameraPoint> clipNear(const std::vector<CameraPoint>& polygon, double zNear) {
    std::vector<CameraPoint> out;
    for (size_t k = 0; k < polygon.size(); ++k) {
        const CameraPoint& a = polygon[k];
        const CameraPoint& b = polygon[(k + 1) % polygon.size()];
        const bool aIn = a.z >= zNear, bIn = b.z >= zNear;
        if (aIn) out.push_back(a);
        if (aIn != bIn) {
            const double t = (zNear - a.z) / (b.z - a.z);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), zNear});
        }
    }
    return out;
}

double sceneExtent(const Scene& scene, const Vec3& eye) {
    Vec3 lo = eye, hi = eye;
    for (const Vec3& v : scene.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    return std::max(length(hi - lo), 1e-300);
}

}  // namespace

SampleBuffer rasterize(const Scene& scene, const CameraFrame& camera, int perPixel) {
    FF_CHECK(perPixel, >=, 1);
    SampleBuffer buffer;
    buffer.perPixel = perPixel;
    buffer.width = camera.width * perPixel;
    buffer.height = camera.height * perPixel;
    buffer.patch.assign(size_t(buffer.width) * size_t(buffer.height), SampleBuffer::kNoPatch);
    ZBuffer zbuffer(scene, buffer);
    // Closer than this the near plane cuts: far below any patch the image can resolve.
    const double zNear = 1e-7 * sceneExtent(scene, camera.eye);
    const auto toScreen = [&](const CameraPoint& p) {
        return ScreenPoint{(p.x / (p.z * camera.tanHalfX) + 1.0) * 0.5 * buffer.width,
                           (1.0 - p.y / (p.z * camera.tanHalfY)) * 0.5 * buffer.height, 1.0 / p.z};
    };
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& patch = scene.patches[i];
        if (dot(patch.normal, camera.eye - patch.vertices[0]) <= 0.0) continue;  // a back face, or edge-on
        for (const std::array<int, 3>& t : triangulatePolygon(patch.vertices, patch.normal)) {
            std::vector<CameraPoint> polygon;
            for (const int k : t) {
                const Vec3 d = patch.vertices[size_t(k)] - camera.eye;
                polygon.push_back({dot(d, camera.right), dot(d, camera.up), dot(d, camera.forward)});
            }
            polygon = clipNear(polygon, zNear);
            for (size_t k = 1; k + 1 < polygon.size(); ++k)
                zbuffer.triangle({toScreen(polygon[0]), toScreen(polygon[k]), toScreen(polygon[k + 1])}, int32_t(i));
        }
    }
    return buffer;
}

}  // namespace ff
