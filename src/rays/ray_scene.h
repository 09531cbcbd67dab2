// The scene as Embree 3 sees it (the only code that includes Embree's headers is ray_scene.cpp): one
// triangle geometry, each patch triangulated (core/polygon.h triangulatePolygon), a triangle -> patch map.
// Precision: positions are float relative to the scene's origin (Scene stores them so), 6e-8 of the
// scene's size; ray origins are passed in double and converted after the callers have offset them.
// Built with RTC_SCENE_FLAG_ROBUST (watertight edges: closed rooms lose no rays between triangles).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

// What a ray from a receiver ends on.
inline constexpr int32_t kRayMissed = -1;    // left the scene
inline constexpr int32_t kRayBackFace = -2;  // hit a patch from behind: occludes, counts for no patch

class RayScene {
public:
    // threads: Embree's build threads (0: all). Throws std::runtime_error when Embree fails.
    explicit RayScene(const Scene& scene, int threads = 0);
    ~RayScene();
    RayScene(const RayScene&) = delete;
    RayScene& operator=(const RayScene&) = delete;

    // Nearest patch along origin + t·direction, t in [0, ∞) (direction need not be unit; both relative
    // to the scene's origin): its index when the ray meets its front (dot(direction, normal) < 0),
    // kRayBackFace when it meets a patch from behind or edge-on, kRayMissed when it meets nothing.
    // Thread-safe.
    int32_t firstPatch(const Vec3& origin, const Vec3& direction) const;

    // Up to 16 rays at once (rtcIntersect16), same answers as firstPatch. count <= 16.
    void firstPatches(const Vec3* origins, const Vec3* directions, int count, int32_t* patches) const;

    // True when the open segment a -> b meets a patch other than skipA and skipB (the pair's own
    // patches, which the segment leaves and reaches). Thread-safe.
    bool segmentBlocked(const Vec3& a, const Vec3& b, uint32_t skipA, uint32_t skipB) const;

    const Scene& scene() const { return scene_; }
    size_t triangleCount() const { return trianglePatch_.size(); }
    // max over patches of |centroid| + radius: the scale the callers' epsilons are relative to.
    double sceneSize() const { return size_; }
    double buildSeconds() const { return buildSeconds_; }

    // "3.13.5": the Embree headers this was built against.
    static std::string embreeVersion();

private:
    struct Impl;
    const Scene& scene_;
    std::unique_ptr<Impl> impl_;
    std::vector<uint32_t> trianglePatch_;
    double size_ = 0.0;
    double buildSeconds_ = 0.0;
};

}  // namespace ff
