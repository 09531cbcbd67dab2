#include "core/message_number.h"
#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace ff {
namespace {

constexpr double kFramingMargin = 1.03;
constexpr int kMaxImageSide = 16384;  // 256 Mi pixels: far beyond any preview, well inside memory

std::string text(const Vec3& v) {
    std::ostringstream s;
    s.precision(6);
    s << v.x << "," << v.y << "," << v.z;
    return s.str();
}

bool finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

double radians(double degrees) {
    return degrees * std::numbers::pi / 180.0;
}

// The field of view and the image size, checked before anything is computed from them.
void checkView(double fovY, int width, int height) {
    if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
        throw InputError::ofParameter("image size", "must be 1 to " + std::to_string(kMaxImageSide) +
                                                        " pixels a side, got " + std::to_string(width) + "x" +
                                                        std::to_string(height));
    if (!(fovY > 0.0 && fovY < 180.0))
        throw InputError::ofParameter("field of view", "must be in (0, 180) degrees, got " + messageNumber(fovY));
}

}  // namespace

void checkCamera(const Camera& c) {
    checkView(c.fovY, c.width, c.height);
    if (!finite(c.eye) || !finite(c.target) || !finite(c.up))
        throw InputError::ofParameter("camera", "eye, target and up must be finite");
    const Vec3 view = c.target - c.eye;
    const double scale = std::max({length(c.eye), length(c.target), 1e-300});
    if (length(view) <= 1e-12 * scale)
        throw InputError::ofParameter("camera", "the eye " + text(c.eye) + " is on the target: it looks nowhere");
    if (length(cross(view / length(view), c.up)) <= 1e-9 * length(c.up))
        throw InputError::ofParameter("camera", "up " + text(c.up) +
                                                    " is zero or along the view from eye to target: it gives the "
                                                    "image no up");
}

Camera framingCamera(const Scene& scene, const Vec3& direction, const Vec3& up, double fovY, int width, int height) {
    checkView(fovY, width, height);
    Vec3 lo = scene.vertices.empty() ? Vec3{0.0} : scene.vertices[0], hi = lo;
    for (const Vec3& v : scene.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    Camera c;
    c.target = scene.origin + 0.5 * (lo + hi);
    c.up = up;
    c.fovY = fovY;
    c.width = width;
    c.height = height;
    const Vec3 back = direction / length(direction);
    const Vec3 right = glm::normalize(cross(-back, up));
    const Vec3 trueUp = cross(right, -back);
    const double tanY = std::tan(radians(fovY) / 2.0), tanX = tanY * double(width) / double(height);
    // A corner r (from the target) at depth d − r·back in front of an eye at distance d is in view when
    // |r·right| <= tanX (d − r·back) and |r·up| <= tanY (d − r·back).
    double distance = 0.0;
    for (int k = 0; k < 8; ++k) {
        const Vec3 corner{(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
        const Vec3 r = scene.origin + corner - c.target;
        distance = std::max(distance, dot(r, back) + kFramingMargin * std::abs(dot(r, right)) / tanX);
        distance = std::max(distance, dot(r, back) + kFramingMargin * std::abs(dot(r, trueUp)) / tanY);
    }
    c.eye = c.target + std::max(distance, 1e-300) * back;
    return c;
}

CameraFrame cameraFrame(const Camera& c, const Scene& scene) {
    checkCamera(c);
    CameraFrame f;
    f.eye = c.eye - scene.origin;
    f.forward = glm::normalize(c.target - c.eye);
    f.right = glm::normalize(cross(f.forward, c.up));
    f.up = cross(f.right, f.forward);
    f.tanHalfY = std::tan(radians(c.fovY) / 2.0);
    f.tanHalfX = f.tanHalfY * double(c.width) / double(c.height);
    f.width = c.width;
    f.height = c.height;
    return f;
}

}  // namespace ff
