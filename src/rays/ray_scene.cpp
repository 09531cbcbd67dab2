#include "rays/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/error.h"
#include "core/coincidence.h"
#include "core/polygon.h"

namespace ff {

namespace {

// Embree reports errors through a callback; the first one is kept and thrown after the call that
// caused it (throwing through Embree's C interface is not allowed).
struct ErrorState {
    RTCError code = RTC_ERROR_NONE;
    std::string message;
};

void recordError(void* user, RTCError code, const char* message) {
    auto* state = static_cast<ErrorState*>(user);
    if (state->code == RTC_ERROR_NONE) {
        state->code = code;
        state->message = message ? message : "";
    }
}

// What a geometry's filters need: the scene and the patch of each of the geometry's triangles.
struct GeometryData {
    const Scene* scene;
    const uint32_t* trianglePatch;
};

// The context of occlusion queries: Embree's own first, so the filter can recover the pair from the
// RTCIntersectContext* it is handed (pointer-interconvertible, standard layout).
struct SkipContext {
    RTCIntersectContext context;
    uint32_t skipA, skipB;
};
static_assert(std::is_standard_layout_v<SkipContext>);

bool contains(const std::vector<int>& list, uint32_t patch) {
    return std::find(list.begin(), list.end(), int(patch)) != list.end();
}

// True when `patch` lies in the plane of `own` and overlaps it (twin, base or subsurface): a segment
// that leaves `own` cannot be blocked by it (a surface never hides what lies in its own plane).
bool coincidentWith(const Scene& scene, uint32_t patch, uint32_t own) {
    const Patch& p = scene.patches[own];
    return contains(p.twins, patch) || contains(p.subsurfaces, patch) || p.base == int(patch);
}

void skipOwnPatches(const RTCFilterFunctionNArguments* args) {
    const auto* c = reinterpret_cast<const SkipContext*>(args->context);
    const auto* g = static_cast<const GeometryData*>(args->geometryUserPtr);
    for (unsigned k = 0; k < args->N; ++k) {
        if (args->valid[k] != -1) continue;
        const uint32_t patch = g->trianglePatch[RTCHitN_primID(args->hit, args->N, k)];
        if (patch == c->skipA || patch == c->skipB || coincidentWith(*g->scene, patch, c->skipA) ||
            coincidentWith(*g->scene, patch, c->skipB))
            args->valid[k] = 0;
    }
}

// Nearest hits on coincident patches (core/coincidence.h): a back-face hit inside a twin loses to the
// twin's front face at the same distance, and a hit on a base inside one of its subsurfaces loses to
// the subsurface. Embree hands the candidate's distance in the ray's tfar.
void resolveCoincidentHits(const RTCFilterFunctionNArguments* args) {
    const auto* g = static_cast<const GeometryData*>(args->geometryUserPtr);
    for (unsigned k = 0; k < args->N; ++k) {
        if (args->valid[k] != -1) continue;
        const Patch& p = g->scene->patches[g->trianglePatch[RTCHitN_primID(args->hit, args->N, k)]];
        const Vec3 d{RTCRayN_dir_x(args->ray, args->N, k), RTCRayN_dir_y(args->ray, args->N, k),
                     RTCRayN_dir_z(args->ray, args->N, k)};
        const Vec3 x = Vec3{RTCRayN_org_x(args->ray, args->N, k), RTCRayN_org_y(args->ray, args->N, k),
                            RTCRayN_org_z(args->ray, args->N, k)} +
                       double(RTCRayN_tfar(args->ray, args->N, k)) * d;
        const std::vector<int>& covers = dot(d, p.normal) < 0.0 ? p.subsurfaces : p.twins;
        for (const int q : covers) {
            if (pointInPatch(g->scene->patches[size_t(q)], x)) {
                args->valid[k] = 0;
                break;
            }
        }
    }
}

}  // namespace

struct RayScene::Impl {
    ErrorState error;
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    GeometryData data[2];  // 0: plain patches, 1: coincident ones (twins, bases, subsurfaces)
    uint32_t firstTriangle[2] = {0, 0};  // where each geometry's triangles start in trianglePatch_

    void check(const char* what) {
        if (error.code == RTC_ERROR_NONE && device) {
            const RTCError code = rtcGetDeviceError(device);
            if (code != RTC_ERROR_NONE) error.code = code;
        }
        if (error.code != RTC_ERROR_NONE) {
            std::string m = "Embree: ";
            m += what;
            m += " failed (error ";
            m += std::to_string(int(error.code));
            m += error.message.empty() ? ")" : "): " + error.message;
            throw std::runtime_error(m);
        }
    }
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

RayScene::RayScene(const Scene& scene, int threads) : scene_(scene), impl_(std::make_unique<Impl>()) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string config;
    if (threads > 0) config = "threads=" + std::to_string(threads);
    impl_->device = rtcNewDevice(config.c_str());
    if (!impl_->device) {
        throw std::runtime_error("Embree: rtcNewDevice failed (error " +
                                 std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    }
    rtcSetDeviceErrorFunction(impl_->device, recordError, &impl_->error);

    // Two triangle geometries: the coincident patches get the nearest-hit filter, the rest run without.
    std::vector<float> positions[2];
    std::vector<uint32_t> indices[2];
    std::vector<uint32_t> patchOf[2];
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& p = scene.patches[i];
        size_ = std::max(size_, length(p.centroid) + p.radius);
        const int g = p.twins.empty() && p.subsurfaces.empty() && p.base < 0 ? 0 : 1;
        const uint32_t base = uint32_t(positions[g].size() / 3);
        for (const Vec3& v : p.vertices) {
            positions[g].push_back(float(v.x));
            positions[g].push_back(float(v.y));
            positions[g].push_back(float(v.z));
        }
        for (const auto& t : triangulatePolygon(p.vertices, p.normal)) {
            for (int k : t) indices[g].push_back(base + uint32_t(k));
            patchOf[g].push_back(uint32_t(i));
        }
    }
    impl_->firstTriangle[1] = uint32_t(patchOf[0].size());
    trianglePatch_ = patchOf[0];
    trianglePatch_.insert(trianglePatch_.end(), patchOf[1].begin(), patchOf[1].end());
    FF_CHECK(trianglePatch_.size(), >, 0u);

    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    for (unsigned g = 0; g < 2; ++g) {
        if (patchOf[g].empty()) continue;
        RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        impl_->check("rtcNewGeometry");
        auto* vertexBuffer = static_cast<float*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions[g].size() / 3));
        auto* indexBuffer = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), patchOf[g].size()));
        impl_->check("rtcSetNewGeometryBuffer");
        std::copy(positions[g].begin(), positions[g].end(), vertexBuffer);
        std::copy(indices[g].begin(), indices[g].end(), indexBuffer);
        impl_->data[g] = {&scene, trianglePatch_.data() + impl_->firstTriangle[g]};
        rtcSetGeometryUserData(geometry, &impl_->data[g]);
        rtcSetGeometryOccludedFilterFunction(geometry, skipOwnPatches);
        if (g == 1) rtcSetGeometryIntersectFilterFunction(geometry, resolveCoincidentHits);
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(impl_->scene, geometry, g);
        rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(impl_->scene);
    impl_->check("building the ray-casting scene");
    buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RayScene::~RayScene() = default;

int32_t RayScene::firstPatch(const Vec3& origin, const Vec3& direction) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = float(origin.x);
    rh.ray.org_y = float(origin.y);
    rh.ray.org_z = float(origin.z);
    rh.ray.tnear = 0.0f;
    rh.ray.dir_x = float(direction.x);
    rh.ray.dir_y = float(direction.y);
    rh.ray.dir_z = float(direction.z);
    rh.ray.time = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return kRayMissed;
    const uint32_t patch = trianglePatch_[impl_->firstTriangle[rh.hit.geomID] + rh.hit.primID];
    return dot(direction, scene_.patches[patch].normal) < 0.0 ? int32_t(patch) : kRayBackFace;
}

void RayScene::firstPatches(const Vec3* origins, const Vec3* directions, int count, int32_t* patches) const {
    FF_CHECK(count, <=, 16);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) int valid[16];
    alignas(64) RTCRayHit16 rh;
    for (int k = 0; k < 16; ++k) {
        valid[k] = k < count ? -1 : 0;
        const Vec3& o = origins[k < count ? k : 0];
        const Vec3& d = directions[k < count ? k : 0];
        rh.ray.org_x[k] = float(o.x);
        rh.ray.org_y[k] = float(o.y);
        rh.ray.org_z[k] = float(o.z);
        rh.ray.tnear[k] = 0.0f;
        rh.ray.dir_x[k] = float(d.x);
        rh.ray.dir_y[k] = float(d.y);
        rh.ray.dir_z[k] = float(d.z);
        rh.ray.time[k] = 0.0f;
        rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
        rh.ray.mask[k] = ~0u;
        rh.ray.id[k] = unsigned(k);
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &context, &rh);
    for (int k = 0; k < count; ++k) {
        if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
            patches[k] = kRayMissed;
            continue;
        }
        const uint32_t patch = trianglePatch_[impl_->firstTriangle[rh.hit.geomID[k]] + rh.hit.primID[k]];
        patches[k] = dot(directions[k], scene_.patches[patch].normal) < 0.0 ? int32_t(patch) : kRayBackFace;
    }
}

bool RayScene::segmentBlocked(const Vec3& a, const Vec3& b, uint32_t skipA, uint32_t skipB) const {
    SkipContext c;
    rtcInitIntersectContext(&c.context);
    c.skipA = skipA;
    c.skipB = skipB;
    const Vec3 d = b - a;
    RTCRay ray;
    ray.org_x = float(a.x);
    ray.org_y = float(a.y);
    ray.org_z = float(a.z);
    ray.tnear = 0.0f;
    ray.dir_x = float(d.x);
    ray.dir_y = float(d.y);
    ray.dir_z = float(d.z);
    ray.time = 0.0f;
    ray.tfar = 1.0f;
    ray.mask = ~0u;
    ray.id = 0;
    ray.flags = 0;
    rtcOccluded1(impl_->scene, &c.context, &ray);
    // Embree sets tfar to -inf when the ray is occluded.
    return !(ray.tfar >= 0.0f);
}

std::string RayScene::embreeVersion() {
    return std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
           std::to_string(RTC_VERSION_PATCH);
}

}  // namespace ff
