// Small scenes for the item-buffer tests, built with the origin fixed at 0 so that points and
// polygons in the tests are in the scene's own coordinates.
#pragma once
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff::test {

// Vertices o, o+e1, o+e1+e2, o+e2: counter-clockwise about e1 × e2 (the front normal).
inline std::vector<Vec3> quad(const Vec3& o, const Vec3& e1, const Vec3& e2) {
    return {o, o + e1, o + e1 + e2, o + e2};
}

class TestScene {
public:
    explicit TestScene(std::string name) : builder_(std::move(name)) { builder_.fixOrigin(Vec3(0.0)); }
    int add(const std::vector<Vec3>& polygon, const std::string& surface = "patch") {
        std::vector<int> ids;
        for (const Vec3& p : polygon) ids.push_back(builder_.addVertex(p));
        builder_.addPatch(ids, builder_.surface(surface));
        polygons_.push_back(polygon);
        return static_cast<int>(polygons_.size()) - 1;
    }
    Scene build() { return builder_.build(); }
    const std::vector<Vec3>& polygon(int k) const { return polygons_[static_cast<size_t>(k)]; }

private:
    SceneBuilder builder_;
    std::vector<std::vector<Vec3>> polygons_;
};

// The closed unit cube [0,1]^3, six inward quads. Patch order: floor (z=0), ceiling (z=1), x=0, x=1,
// y=0, y=1.
enum CubeFace { kFloor = 0, kCeiling, kWallX0, kWallX1, kWallY0, kWallY1 };
inline TestScene unitCube() {
    const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
    TestScene s("test:unit-cube");
    s.add(quad({0, 0, 0}, x, y), "floor");
    s.add(quad({0, 0, 1}, y, x), "ceiling");
    s.add(quad({0, 0, 0}, y, z), "x0");
    s.add(quad({1, 0, 0}, z, y), "x1");
    s.add(quad({0, 0, 0}, z, x), "y0");
    s.add(quad({0, 1, 0}, x, z), "y1");
    return s;
}

}  // namespace ff::test
