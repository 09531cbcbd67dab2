#include "core/eye_placement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/polygon.h"

namespace ff {

namespace {

// A patch through the point that makes less than this sine with the receiver's tangent plane is grazing:
// it is neither nudged off nor counted in the clearance. Its exact contribution (the limit from its front
// side) is below sine²/4 = 2.5e-7, under what any point method resolves, and a nudge off it would have
// to be 1/sine floors long to clear it.
constexpr double kGrazingSine = 1e-3;

double largestCoordinate(const Vec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

}  // namespace

EyePlacer::EyePlacer(const Scene& scene, double sceneSize) : scene_(scene), tree_(scene), sceneSize_(sceneSize) {
    for (const Patch& q : scene.patches) {
        maxTolerance_ = std::max(maxTolerance_, onPolygonTolerance(q.vertices));
        double c = 0.0;
        for (const Vec3& v : q.vertices) c = std::max(c, largestCoordinate(v));
        largestCoordinate_.push_back(c);
    }
}

double EyePlacer::floorAt(double coordinate) const {
    return kFloorUlps * 0x1p-24 * std::max(coordinate, 1e-6 * sceneSize_);
}

EyePlacement EyePlacer::place(const Vec3& point, const Vec3& normal) const {
    EyePlacement e;
    // The float floor: positions are rounded relative to their own size, so the largest coordinate of
    // the point and of the patches it lies on (its own among them: the plane the eye must clear).
    double coordinate = largestCoordinate(point);

    // 1. Patches the point lies on: the nudge off them, towards their front along the tangent plane.
    Vec3 push{0.0};
    double minSine = 1.0, minRadius = std::numeric_limits<double>::infinity();
    std::vector<size_t> grazing;  // touched, but neither nudged off nor in the clearance
    tree_.nearestFirst(point, maxTolerance_, [&](size_t j) {
        const Patch& q = scene_.patches[j];
        const double tolerance = onPolygonTolerance(q.vertices);
        if (pointPolygonDistance(point, q.vertices, q.normal) > tolerance) return maxTolerance_;
        coordinate = std::max(coordinate, largestCoordinate_[j]);
        double above = -std::numeric_limits<double>::infinity();
        for (const Vec3& v : q.vertices) above = std::max(above, dot(normal, v - point));
        if (above <= tolerance) return maxTolerance_;  // in or behind the tangent plane: never seen
        const Vec3 m = q.normal - dot(normal, q.normal) * normal;
        const double sine = length(m);
        bool onOutline = false;
        for (size_t k = 0; k < q.vertices.size() && !onOutline; ++k)
            onOutline = pointSegmentDistance(point, q.vertices[k], q.vertices[(k + 1) % q.vertices.size()]) <= tolerance;
        // Inside the patch, facing its front: the offset along the normal moves the eye in front of it,
        // as the limit asks, and never through it.
        if (sine < kGrazingSine || (!onOutline && dot(normal, q.normal) > 0.0)) {
            grazing.push_back(j);
            return maxTolerance_;
        }
        push += m / sine;
        minSine = std::min(minSine, sine);
        minRadius = std::min(minRadius, q.radius);
        ++e.touched;
        return maxTolerance_;
    });
    e.floor = floorAt(coordinate);
    e.point = point;
    const double pushLength = length(push);
    if (e.touched > 0 && pushLength > 0.0) {
        const double nudge = std::min(kNudgeFloorMultiple * e.floor / minSine, kMaxNudge * minRadius);
        e.point = point + nudge * (push / pushLength);
    }

    // 2. Clearance: the nearest part of a patch more than a floor above the tangent plane (what is closer
    // to the plane than that, float positions put on either side of it). The nearest patch's own
    // coordinates then raise the floor if they are larger (its plane is rounded as much).
    const Vec3 raised = e.point + e.floor * normal;
    size_t nearest = scene_.patches.size();
    const double best = tree_.nearestFirst(e.point, std::numeric_limits<double>::infinity(), [&](size_t j) {
        const Patch& q = scene_.patches[j];
        double current = e.clearance;
        if (std::find(grazing.begin(), grazing.end(), j) != grazing.end()) return current;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Vec3& v : q.vertices) {
            const double d = dot(normal, v - raised);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
        if (hi <= 0.0) {
            // Within a floor of the plane: float cannot tell it from the receiver's own plane. That loses
            // nothing for a patch facing away or along (a coplanar tile, up to rounding), but a patch facing
            // the receiver from just above (a ceiling 1e-8 up) may carry all of its row: it counts, at its
            // distance, and will be unresolved if near.
            if (dot(q.normal, normal) >= 0.0 || hi + e.floor <= onPolygonTolerance(q.vertices)) return current;
            const double d = pointPolygonDistance(e.point, q.vertices, q.normal);
            if (d < e.clearance) {
                e.clearance = d;
                nearest = j;
            }
            return e.clearance;
        }
        double d;
        if (lo >= 0.0) {
            d = pointPolygonDistance(e.point, q.vertices, q.normal);
        } else {
            const std::vector<Vec3> front = clipToHalfSpace(q.vertices, raised, normal);
            if (front.size() < 3) return current;
            d = pointPolygonDistance(e.point, front, q.normal);
        }
        if (d < e.clearance) {
            e.clearance = d;
            nearest = j;
        }
        return e.clearance;
    });
    e.clearance = best;
    if (nearest < scene_.patches.size()) e.floor = std::max(e.floor, floorAt(largestCoordinate_[nearest]));

    // 3. The offset.
    e.offset = std::max(std::min(kMaxOffset * sceneSize_, kClearanceFraction * e.clearance), e.floor);
    e.unresolved = e.clearance < kResolvedFloors * e.floor;
    // Closer than two floors: the eye halfway, between the planes at least in exact arithmetic (at the
    // floor, above the patch in front, it would miss that patch for certain).
    if (e.clearance < 2.0 * e.floor && e.clearance > 0.0) e.offset = 0.5 * e.clearance;
    e.eye = e.point + e.offset * normal;
    return e;
}

namespace {

bool worseTie(double clearance, const Vec3& point, double than, const Vec3& thanPoint) {
    if (clearance != than) return clearance < than;
    return point.x != thanPoint.x ? point.x < thanPoint.x
           : point.y != thanPoint.y ? point.y < thanPoint.y
                                    : point.z < thanPoint.z;
}

}  // namespace

void EyeStats::add(const EyePlacement& e) {
    ++receivers;
    nudged += e.touched > 0;
    unresolved += e.unresolved;
    minOffset = std::min(minOffset, e.offset);
    maxOffset = std::max(maxOffset, e.offset);
    minClearance = std::min(minClearance, e.clearance);
    // Smallest clearance / floor; ties to the smaller clearance, then the smaller position, so the
    // choice is independent of the order receivers come in (and of how EstimatorPool shares them).
    const double ratio = e.clearance / e.floor, worst = worstClearance / worstFloor;
    if (worstFloor == 0.0 || ratio < worst || (ratio == worst && worseTie(e.clearance, e.point, worstClearance, worstPoint))) {
        worstClearance = e.clearance;
        worstFloor = e.floor;
        worstPoint = e.point;
    }
}

void EyeStats::merge(const EyeStats& o) {
    if (o.receivers == 0) return;
    receivers += o.receivers;
    nudged += o.nudged;
    unresolved += o.unresolved;
    minOffset = std::min(minOffset, o.minOffset);
    maxOffset = std::max(maxOffset, o.maxOffset);
    minClearance = std::min(minClearance, o.minClearance);
    const double ratio = o.worstClearance / o.worstFloor, worst = worstClearance / worstFloor;
    if (worstFloor == 0.0 || ratio < worst ||
        (ratio == worst && worseTie(o.worstClearance, o.worstPoint, worstClearance, worstPoint))) {
        worstClearance = o.worstClearance;
        worstFloor = o.worstFloor;
        worstPoint = o.worstPoint;
    }
}

nlohmann::json EyeStats::json(const Vec3& origin) const {
    // JSON has no infinity: a receiver with nothing in front has clearance null.
    const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    nlohmann::json j;
    j["receivers"] = receivers;
    j["offset_min"] = receivers ? minOffset : 0.0;
    j["offset_max"] = maxOffset;
    j["clearance_min"] = finite(minClearance);
    j["nudged_off_patches"] = nudged;
    j["unresolved"] = unresolved;
    if (receivers > 0) {
        const Vec3 p = origin + worstPoint;
        j["worst"] = {{"point", {p.x, p.y, p.z}}, {"clearance", finite(worstClearance)}, {"float_floor", worstFloor}};
    }
    j["rule"] = "offset = clamp(1e-3 clearance, float floor, 1e-6 scene size); unresolved: clearance < 32 floors";
    return j;
}

std::string EyeStats::warning(const std::string& method, const Vec3& origin) const {
    if (unresolved == 0) return "";
    // No commas: the study's CSV keeps warnings in one quoted cell and its readers split on commas.
    const Vec3 p = origin + worstPoint;
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s: %zu of %zu receivers have a patch in front closer than float positions resolve there "
                  "(worst: clearance %.3g at (%.9g %.9g %.9g) where %g float floors are %.3g): their rows may "
                  "miss part of it; the exact and contour methods do not have this limit",
                  method.c_str(), unresolved, receivers, worstClearance, p.x, p.y, p.z, kResolvedFloors,
                  kResolvedFloors * worstFloor);
    return text;
}

}  // namespace ff
