#include "raster/item_buffer.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace ff {

ItemBufferLayout ItemBufferLayout::hemicube(int n) {
    FF_CHECK(n, >=, 2);
    FF_CHECK(n % 2, ==, 0);
    ItemBufferLayout l;
    l.method = ProjectionMethod::Hemicube;
    l.resolution = n;
    l.width = n;
    l.height = 3 * n;
    const Vec3 u{1, 0, 0}, v{0, 1, 0}, w{0, 0, 1};
    l.faces.push_back({0, 0, n, n, w, -u, v, -1.0, 1.0, 1.0});
    const Vec3 forwards[4] = {u, -u, v, -v};
    for (int k = 0; k < 4; ++k) {
        const Vec3 f = forwards[k];
        l.faces.push_back({0, n + k * (n / 2), n, n / 2, f, cross(f, w), w, 0.0, 1.0, 1.0});
    }
    return l;
}

ItemBufferLayout ItemBufferLayout::plane(int n, double halfWidth) {
    FF_CHECK(n, >=, 2);
    FF_CHECK(halfWidth, >, 0.0);
    ItemBufferLayout l;
    l.method = ProjectionMethod::Plane;
    l.resolution = n;
    l.planeHalfWidth = halfWidth;
    l.width = n;
    l.height = n;
    l.faces.push_back({0, 0, n, n, {0, 0, 1}, {-1, 0, 0}, {0, 1, 0}, -halfWidth, halfWidth, halfWidth});
    return l;
}

std::string ItemBufferLayout::describe() const {
    std::ostringstream s;
    if (method == ProjectionMethod::Hemicube) {
        s << "hemicube atlas " << width << "x" << height << ": top, +u, -u, +v, -v (rows bottom-up)";
    } else {
        s << "single plane " << width << "x" << height << ", half-width " << planeHalfWidth << " at distance 1";
    }
    return s.str();
}

namespace {
double faceCoordinate(double lo, double hi, int count, double x) {
    // 2x - count is exact for the half-integers used (|x| < 2^51), so the symmetric form is exactly odd.
    const double n = static_cast<double>(count);
    if (lo == -hi) return hi * (2.0 * x - n) / n;
    return lo + (hi - lo) * x / n;
}
}  // namespace

double faceS(const FaceRect& face, double x) { return faceCoordinate(-face.sMax, face.sMax, face.width, x); }
double faceT(const FaceRect& face, double y) { return faceCoordinate(face.tMin, face.tMax, face.height, y); }

}  // namespace ff
