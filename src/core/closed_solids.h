// Closed, consistently oriented groups of patches (a box's six faces, a room's walls), found from the
// mesh's edges, for back-face skipping in shadow computations: a ray that starts on the side a closed
// surface's normals face (R+) and meets the surface meets it first at a face seen from the front,
// since a back-face crossing goes from R- into R+. So, seen from such a viewpoint, the union of the
// faces' shadows is the union of the front faces' shadows, and the back faces can be skipped.
//
// A group is closed when every edge of its patches (vertices matched by exact position, so duplicated
// vertices join) is used by exactly two of them, in opposite directions: T-junctions, open boxes and
// non-manifold edges leave it out (no skipping, the shadows are then computed from every face). Which
// side of a group a patch lies on comes from the winding number at its centroid (the signed solid
// angles of the group's faces over 4π); a centroid on the surface or a winding number that is not
// within 0.1 of an integer counts as unknown (no skipping). Assumes patches do not pass through closed
// solids (a scene whose surfaces interpenetrate is malformed anyway).
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "core/scene.h"

namespace ff {

class ClosedSolids {
public:
    explicit ClosedSolids(const Scene& scene);

    // The blocker's faces seen from behind can be skipped for viewpoints on `viewer`.
    bool backFacesSkippable(size_t viewer, size_t blocker) const {
        const int c = component_[blocker];
        return c >= 0 && positive_[viewer * count_ + size_t(c)] != 0;
    }
    size_t count() const { return count_; }
    // -1 for patches in no closed group.
    int component(size_t patch) const { return component_[patch]; }
    // The patch's convex shell, else -1: a group joined by edges used once each way, with outward
    // normals (every vertex of the group on or behind every face's plane, to 1e-9 of the group's
    // size; groups up to 2000 faces), closed or open where one planar hole is missing (a box without
    // its bottom). A segment between two points outside the shell's hull that meets the hull meets
    // the shell (a line crosses the hole's plane once), so the shell blocks as the convex hull does, and
    // the viewpoints that see none of a target past a convex set form a convex set (a segment from
    // between two hidden viewpoints to a target point crosses the chord of their blocking points). So
    // a target hidden at an element's corners by one shell alone is hidden from all of the element.
    int convexShell(size_t patch) const { return shell_[patch]; }
    // The patch's convex group, else -1: as a convex shell, but with up to kMaxHoles planar holes (a
    // table leg's tube, open at both ends, has two). A segment between points outside its hull that
    // meets the hull meets the group, unless it passes through two holes: so where o and q lie on the
    // group's side of all its holes' planes but one, its faces hide what its hull hides. Numbered apart
    // from convexShell; its holes by shellHoles.
    int convexGroup(size_t patch) const { return silhouette_[patch]; }
    // A hole: its plane, the normal pointing to the side the group lies on, and its bounding box.
    // cover: for a group with several holes, a convex patch outside the group in the hole's plane that
    // holds the whole loop (a table top over its leg's tube), else -1. A segment through a covered hole
    // meets that patch, so the hole lets nothing through unless the segment ends on the patch.
    struct Hole {
        Vec3 normal{0.0};
        Vec3 point{0.0};
        Vec3 lo{0.0}, hi{0.0};
        int cover = -1;
    };
    const std::vector<Hole>& groupHoles(int group) const { return holes_[size_t(group)]; }
    size_t groupCount() const { return holes_.size(); }
    static constexpr size_t kMaxHoles = 4;
    // Every patch lies in a closed group and inside one inward closed group (a closed room with closed
    // solids in it): then a row of F can only sum to 1, less what faces touching it hide (none unless
    // two patches lie face to face on one plane).
    bool enclosed() const { return enclosed_; }
    size_t shellCount() const { return shells_; }

private:
    std::vector<int> component_;
    size_t count_ = 0;
    std::vector<uint8_t> positive_;  // [patch * count_ + group]: the patch lies in the group's R+
    std::vector<int> shell_;         // per patch: its convex shell, or -1
    std::vector<int> silhouette_;    // per patch: its convex group, or -1
    std::vector<std::vector<Hole>> holes_;  // per convex group
    size_t shells_ = 0;
    bool enclosed_ = false;
    std::vector<Vec3> position_;     // per vertex id (matched by position)
    // Hole::cover for each of `holes` of the convex group `group` (tol: the group's length tolerance).
    void coverHoles(const std::vector<Patch>& patches, const std::vector<size_t>& group, std::vector<Hole>& holes,
                    double tol) const;
    void findConvexShells(const std::vector<Patch>& patches,
                          const std::map<std::pair<int, int>, std::vector<int>>& edges, std::vector<int>& parent);
};

// Signed solid angle of the planar polygon seen from p, positive when p sees its front (the side its
// normal points to); |value| <= 2π. Exact (Van Oosterom and Strackee 1983 on the fan's triangles).
double signedSolidAngle(const Vec3& p, std::span<const Vec3> polygon);

}  // namespace ff
