#include "mc/ray_scene.h"

#include <embree3/rtcore.h>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/error.h"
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

// The context of occlusion queries: Embree's own first, so the filter can recover the pair from the
// RTCIntersectContext* it is handed (pointer-interconvertible, standard layout).
struct SkipContext {
    RTCIntersectContext context;
    const uint32_t* trianglePatch;
    uint32_t skipA, skipB;
};
static_assert(std::is_standard_layout_v<SkipContext>);

void skipOwnPatches(const RTCFilterFunctionNArguments* args) {
    const auto* c = reinterpret_cast<const SkipContext*>(args->context);
    for (unsigned k = 0; k < args->N; ++k) {
        if (args->valid[k] != -1) continue;
        const uint32_t patch = c->trianglePatch[RTCHitN_primID(args->hit, args->N, k)];
        if (patch == c->skipA || patch == c->skipB) args->valid[k] = 0;
    }
}

}  // namespace

struct RayScene::Impl {
    ErrorState error;
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;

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

    std::vector<float> positions;
    std::vector<uint32_t> indices;
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& p = scene.patches[i];
        size_ = std::max(size_, length(p.centroid) + p.radius);
        const uint32_t base = uint32_t(positions.size() / 3);
        for (const Vec3& v : p.vertices) {
            positions.push_back(float(v.x));
            positions.push_back(float(v.y));
            positions.push_back(float(v.z));
        }
        for (const auto& t : triangulatePolygon(p.vertices, p.normal)) {
            for (int k : t) indices.push_back(base + uint32_t(k));
            trianglePatch_.push_back(uint32_t(i));
        }
    }
    FF_CHECK(trianglePatch_.size(), >, 0u);

    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    impl_->check("rtcNewGeometry");
    auto* vertexBuffer = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size() / 3));
    auto* indexBuffer = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), trianglePatch_.size()));
    impl_->check("rtcSetNewGeometryBuffer");
    std::copy(positions.begin(), positions.end(), vertexBuffer);
    std::copy(indices.begin(), indices.end(), indexBuffer);
    // Only occlusion queries skip patches; nearest-hit queries run without a filter.
    rtcSetGeometryOccludedFilterFunction(geometry, skipOwnPatches);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);
    rtcReleaseGeometry(geometry);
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
    const uint32_t patch = trianglePatch_[rh.hit.primID];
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
        const uint32_t patch = trianglePatch_[rh.hit.primID[k]];
        patches[k] = dot(directions[k], scene_.patches[patch].normal) < 0.0 ? int32_t(patch) : kRayBackFace;
    }
}

bool RayScene::segmentBlocked(const Vec3& a, const Vec3& b, uint32_t skipA, uint32_t skipB) const {
    SkipContext c;
    rtcInitIntersectContext(&c.context);
    c.trianglePatch = trianglePatch_.data();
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
