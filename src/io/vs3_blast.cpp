// F 3a corners after NREL/View3D-3.2 src/getdat.c GetVS3Da (ca = -cos a, sa = sin a; x = X + u ca -
// v ct sa, y = Y + u sa + v ct ca, z = Z + v st), with sines and cosines of whole quadrants exact.
#include "io/vs3_blast.h"

#include <cmath>
#include <numbers>

namespace ff {

namespace {

// sin and cos of an angle in degrees, exact at multiples of 90 (so a wall at azimuth 90 lies exactly
// in its plane, as the F 3 file with the same corners does).
void sinCosDegrees(double degrees, double& s, double& c) {
    double r = std::fmod(degrees, 360.0);
    if (r < 0.0) r += 360.0;
    const double quadrant = std::nearbyint(r / 90.0);
    const double t = (r - 90.0 * quadrant) * (std::numbers::pi / 180.0);
    const double st = std::sin(t), ct = std::cos(t);
    switch (static_cast<int>(quadrant) % 4) {
        case 0:
            s = st, c = ct;
            break;
        case 1:
            s = ct, c = -st;
            break;
        case 2:
            s = -st, c = -ct;
            break;
        default:
            s = -ct, c = st;
            break;
    }
}

}  // namespace

std::vector<Vec3> blastCorners(const Vec3& origin, double azimuth, double tilt, std::span<const BlastPoint> points) {
    double sa = 0.0, ca = 0.0, st = 0.0, ct = 0.0;
    sinCosDegrees(azimuth, sa, ca);
    sinCosDegrees(tilt, st, ct);
    std::vector<Vec3> out;
    out.reserve(points.size());
    for (const auto& [u, v] : points) out.push_back(origin + Vec3{-u * ca - v * ct * sa, u * sa - v * ct * ca, v * st});
    return out;
}

std::vector<BlastPoint> blastRectangle(double width, double height) {
    return {{0.0, height}, {0.0, 0.0}, {width, 0.0}, {width, height}};
}

}  // namespace ff
