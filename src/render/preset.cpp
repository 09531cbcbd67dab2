#include "render/preset.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ff {
namespace {

const Rgb kCornellWhite{0.725, 0.71, 0.68};
const Rgb kCornellRed{0.63, 0.065, 0.05};
const Rgb kCornellGreen{0.14, 0.45, 0.091};
const Rgb kCornellLightReflectance{0.78};
const Rgb kCornellLightEmission{17.0, 12.0, 4.0};
constexpr double kDefaultReflectance = 0.75;

bool hasSurface(const Scene& scene, const std::string& name) {
    return std::find(scene.surfaces.begin(), scene.surfaces.end(), name) != scene.surfaces.end();
}

bool isCornellBox(const Scene& scene) {
    if (!scene.source.starts_with("builtin:cornell")) return false;
    for (const char* name : {"floor", "ceiling", "back", "left", "right"})
        if (!hasSurface(scene, name)) return false;
    return true;
}

// The Cornell box's light, in the fractions of the room where the original hangs.
SurfaceCutout cornellLight(const Scene& scene) {
    const int ceiling =
        int(std::find(scene.surfaces.begin(), scene.surfaces.end(), "ceiling") - scene.surfaces.begin());
    Vec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
    for (const Patch& p : scene.patches)
        if (p.surface == ceiling)
            for (const Vec3& v : p.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    const Vec3 size = hi - lo;
    SurfaceCutout light;
    light.surface = "ceiling";
    light.name = "light";
    const double x0 = 213.0 / 556.0, x1 = 343.0 / 556.0, y0 = 227.0 / 559.2, y1 = 332.0 / 559.2;
    light.corner = scene.origin + Vec3{lo.x + x0 * size.x, lo.y + y0 * size.y, 0.5 * (lo.z + hi.z)};
    light.edgeU = Vec3{(x1 - x0) * size.x, 0.0, 0.0};
    light.edgeV = Vec3{0.0, (y1 - y0) * size.y, 0.0};
    return light;
}

// The highest surface facing down (a ceiling), else the highest surface.
int defaultLight(const Scene& scene) {
    const size_t n = scene.surfaces.size();
    std::vector<double> area(n, 0.0), normalZ(n, 0.0), height(n, 0.0);
    for (const Patch& p : scene.patches) {
        if (p.obstruction) continue;
        const size_t s = size_t(p.surface);
        area[s] += p.area;
        normalZ[s] += p.area * p.normal.z;
        height[s] += p.area * p.centroid.z;
    }
    int best = -1, highest = -1;
    for (size_t s = 0; s < n; ++s) {
        if (area[s] <= 0.0) continue;
        const double z = height[s] / area[s];
        if (highest < 0 || z > height[size_t(highest)] / area[size_t(highest)]) highest = int(s);
        if (normalZ[s] / area[s] < -0.5 && (best < 0 || z > height[size_t(best)] / area[size_t(best)])) best = int(s);
    }
    return best >= 0 ? best : highest;
}

}  // namespace

RenderPreset renderPreset(const Scene& scene) {
    RenderPreset preset;
    if (isCornellBox(scene)) {
        preset.name = "cornell";
        preset.cutouts.push_back(cornellLight(scene));
        preset.viewDirection = {0.0, -1.0, 0.0};
    } else {
        preset.name = "default";
        const double yaw = 30.0 * std::numbers::pi / 180.0, pitch = 25.0 * std::numbers::pi / 180.0;
        preset.viewDirection = {std::sin(yaw) * std::cos(pitch), -std::cos(yaw) * std::cos(pitch), std::sin(pitch)};
    }
    return preset;
}

Materials presetMaterials(const RenderPreset& preset, const Scene& refined) {
    Materials m;
    m.surfaces.assign(refined.surfaces.size(), Material{});
    if (preset.name == "cornell") {
        for (size_t s = 0; s < refined.surfaces.size(); ++s) {
            const std::string& name = refined.surfaces[s];
            Material& material = m.surfaces[s];
            material.reflectance = name == "left" ? kCornellRed : name == "right" ? kCornellGreen : kCornellWhite;
            if (name == "light") {
                material.reflectance = kCornellLightReflectance;
                material.emission = kCornellLightEmission;
            }
        }
        return m;
    }
    for (Material& material : m.surfaces) material.reflectance = Rgb{kDefaultReflectance};
    const int light = defaultLight(refined);
    if (light >= 0) m.surfaces[size_t(light)].emission = Rgb{1.0};
    return m;
}

}  // namespace ff
