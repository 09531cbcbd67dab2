// Scenes shared by the ray-casting tests.
#pragma once
#include <vector>

#include "core/scene.h"

namespace ff::test {

// The occluded oracle of the hemicube tests: patch 0 the target [-1,1]² at z = 2, patch 1 the blocker
// [-h,h]² at z = zb (default h = 0.25, zb = 1), both facing down, patch 2 the floor [-f,f]² at z = 0
// facing up (the receivers' patch). From a floor point x the blocker's shadow on the target's plane is
// the square of centre x (1 - 2/zb) and half-width 2h/zb; while it lies inside the target (|x| <= 0.5
// for the defaults and for zb = 1.5) the visible factor is F(target) - F(blocker), pointwise and hence
// also for a floor patch there (f <= 0.5).
inline Scene blockerScene(double floorHalfWidth = 3.0, double blockerHalfWidth = 0.25, double blockerHeight = 1.0) {
    SceneBuilder b("test:blocker");
    b.fixOrigin(Vec3{0.0});
    const auto quadDown = [&](double h, double z, const char* name) {
        std::vector<int> ids = {b.addVertex({-h, -h, z}), b.addVertex({-h, h, z}), b.addVertex({h, h, z}),
                                b.addVertex({h, -h, z})};
        b.addPatch(ids, b.surface(name));
    };
    quadDown(1.0, 2.0, "target");
    quadDown(blockerHalfWidth, blockerHeight, "blocker");
    const double f = floorHalfWidth;
    std::vector<int> ids = {b.addVertex({-f, -f, 0}), b.addVertex({f, -f, 0}), b.addVertex({f, f, 0}),
                            b.addVertex({-f, f, 0})};
    b.addPatch(ids, b.surface("floor"));
    return b.build();
}

}  // namespace ff::test
