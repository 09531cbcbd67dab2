// Axis-aligned boxes built patch by patch, for tests that put rooms and blocks where the built-in
// scenes do not (several rooms side by side, a room of another size) or that need a box's vertices
// unshared. builtin:cube?n=K&box=S is the same room and block up to the patch order and each patch's
// first vertex (tests/core/boxes_test.cpp checks it).
#pragma once
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff::test {

enum class BoxNormals { Inward, Outward };  // a room, or a block
// A box's faces in the order addBox adds them: kBoxX0 is the face x = lo.x.
enum BoxFace { kBoxX0, kBoxX1, kBoxY0, kBoxY1, kBoxZ0, kBoxZ1, kNoBoxFace = -1 };

// The box [lo, hi] with k×k quads per face, all in surface `label`. Faces in the order x0, x1, y0, y1,
// z0, z1 (x0 is the face x = lo.x); a face on `axis` spans (u, v) = ((axis + 1) % 3, (axis + 2) % 3),
// its quads u-column by u-column (a outer, c inner), each quad starting at its corner (a, c) and
// walked +u first when its normal is +axis, else the reverse of that walk. Coordinates are
// lo + (hi - lo)·m/k. Every patch adds its own 4 vertices (none shared, so code that matches vertices
// by position sees them apart). `skip` leaves that face out (an open box).
inline void addBox(SceneBuilder& b, const Vec3& lo, const Vec3& hi, int k, BoxNormals normals,
                   const std::string& label, BoxFace skip = kNoBoxFace) {
    const bool inward = normals == BoxNormals::Inward;
    const int surface = b.surface(label);
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side) {
            if (2 * axis + side == skip) continue;
            // The face at lo (side 0) faces +axis from inside the box, the one at hi faces -axis.
            const bool plusNormal = (side == 0) == inward;
            for (int a = 0; a < k; ++a) {
                for (int c = 0; c < k; ++c) {
                    Vec3 corner[4];
                    const double ua[4] = {double(a), double(a + 1), double(a + 1), double(a)};
                    const double vc[4] = {double(c), double(c), double(c + 1), double(c + 1)};
                    for (int m = 0; m < 4; ++m) {
                        Vec3 x;
                        x[axis] = side == 0 ? lo[axis] : hi[axis];
                        x[u] = lo[u] + (hi[u] - lo[u]) * ua[m] / k;
                        x[v] = lo[v] + (hi[v] - lo[v]) * vc[m] / k;
                        corner[m] = x;
                    }
                    // (u, v) order has normal +axis; reverse for -axis.
                    std::vector<int> ids;
                    for (int m = 0; m < 4; ++m) ids.push_back(b.addVertex(corner[plusNormal ? m : 3 - m]));
                    b.addPatch(ids, surface);
                }
            }
        }
    }
}

// The unit room [0,1]³ (k×k quads per face, surface "room", patches 0 .. 6k²-1) and, for side > 0, the
// block [0.5 - side/2, 0.5 + side/2]³ in it (one quad per face, surface "block", the last 6 patches).
inline Scene roomWithBlock(int k, double side) {
    SceneBuilder b("test:room-with-block");
    addBox(b, Vec3(0.0), Vec3(1.0), k, BoxNormals::Inward, "room");
    if (side > 0.0) addBox(b, Vec3(0.5 - 0.5 * side), Vec3(0.5 + 0.5 * side), 1, BoxNormals::Outward, "block");
    return b.build();
}

}  // namespace ff::test
