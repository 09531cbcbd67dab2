// Stiff point configurations shared by the point-method tests (hemicube, plane, Malley): a receiver very
// close to a huge patch, in any orientation, so that float positions (not exact axis-aligned arithmetic)
// decide what the methods see.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff::test {

// Rotation about the unit `axis` by `angle` radians (Rodrigues).
inline Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return c * v + s * cross(axis, v) + (1.0 - c) * dot(axis, v) * axis;
}

// Two side × side squares, `gap` apart (patch 0 the floor facing up, patch 1 the ceiling facing down),
// turned by `angle` about `axis` and the floor's corner put at `corner`. The origin is the bounding-box
// centre (as for a scene read from a file), so the float positions carry ~6e-8 of side/2.
struct HugeClose {
    Scene scene;
    Vec3 point, normal;  // a receiver on the floor at (0.3, 0.4) side, relative to the scene's origin
};

inline HugeClose hugeClose(double side, double gap, const Vec3& axis = glm::normalize(Vec3{1, 2, 3}),
                           double angle = 0.7, const Vec3& corner = Vec3{0.0}) {
    SceneBuilder b("test:huge-close");
    const auto at = [&](double x, double y, double z) { return corner + rotate(Vec3{x, y, z}, axis, angle); };
    std::vector<int> floor = {b.addVertex(at(0, 0, 0)), b.addVertex(at(side, 0, 0)), b.addVertex(at(side, side, 0)),
                              b.addVertex(at(0, side, 0))};
    std::vector<int> ceiling = {b.addVertex(at(0, 0, gap)), b.addVertex(at(0, side, gap)),
                                b.addVertex(at(side, side, gap)), b.addVertex(at(side, 0, gap))};
    b.addPatch(floor, b.surface("floor"));
    b.addPatch(ceiling, b.surface("ceiling"));
    HugeClose h{b.build(), {}, {}};
    h.point = at(0.3 * side, 0.4 * side, 0) - h.scene.origin;
    h.normal = h.scene.patches[0].normal;
    return h;
}

}  // namespace ff::test
