#include "analytic/point_polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "analytic/cpu_features.h"
#include "analytic/extended.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {

namespace {

constexpr double kInvPi = std::numbers::inv_pi;

// Clipped copy of a polygon without heap traffic for the common small case.
struct SmallPolygon {
    std::array<Vec3, 16> fixed;
    std::vector<Vec3> heap;
    size_t n = 0;
    std::span<const Vec3> view() const {
        return heap.empty() ? std::span<const Vec3>(fixed.data(), n) : std::span<const Vec3>(heap);
    }
};

// Keeps the part of `polygon` with dot(normal, x - point) >= 0 (see clipToHalfSpace); returns false
// when nothing is left.
bool clipAbove(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal, SmallPolygon& out,
               bool& clipped) {
    const size_t n = polygon.size();
    bool anyAbove = false, anyBelow = false;
    for (const Vec3& v : polygon) {
        const double d = dot(normal, v - point);
        anyAbove |= d > 0.0;
        anyBelow |= d < 0.0;
    }
    clipped = anyBelow;
    if (!anyAbove) return false;
    if (!anyBelow) return true;
    if (n + 2 <= out.fixed.size()) {
        // Same arithmetic as clipToHalfSpace, into the fixed buffer.
        size_t m = 0;
        for (size_t k = 0; k < n; ++k) {
            const Vec3& a = polygon[k];
            const Vec3& b = polygon[(k + 1) % n];
            const double da = dot(normal, a - point), db = dot(normal, b - point);
            if (da >= 0.0) out.fixed[m++] = a;
            if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
                const double t = da / (da - db);
                out.fixed[m++] = a + t * (b - a);
            }
        }
        out.n = m;
    } else {
        out.heap = clipToHalfSpace(polygon, point, normal);
        out.n = out.heap.size();
    }
    return out.n >= 3;
}

double kernelQuadrature(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                        const Vec3& polygonNormal, int order) {
    return kInvPi * integrateOverPolygon(polygon, polygonNormal, order, [&](const Vec3& q) {
               const Vec3 a = q - point;
               const double r2 = dot(a, a);
               const double cosP = dot(normal, a), cosQ = -dot(polygonNormal, a);
               return r2 == 0.0 || cosP <= 0.0 || cosQ <= 0.0 ? 0.0 : cosP * cosQ / (r2 * r2);
           });
}

}  // namespace

int gaussOrderForSeparation(double gapOverRadius) {
    const double d = std::max(gapOverRadius, 1e-3);
    const double rho = d + std::sqrt(d * d + 1.0);
    const double n = 17.0 * std::numbers::ln10 / (2.0 * std::log(rho));
    return std::clamp(int(std::ceil(n)) + 1, 2, 64);
}

namespace {

// The contour sum in precision T, with the sum of the absolute terms for the conditioning test.
template <class T>
xp::Conditioned lambertContourIn(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon) {
    using V = xp::V3<T>;
    const size_t n = polygon.size();
    const V nn = V::from(normal);
    T sum = 0, absSum = 0;
    // Differences of the double inputs are formed in T, so nothing is lost before the sum.
    const V p = V::from(point);
    V v = V::from(polygon[0]);
    V a = v - p;
    for (size_t k = 0; k < n; ++k) {
        const V vNext = V::from(polygon[k + 1 < n ? k + 1 : 0]);  // no modulo: a division per edge
        const V aNext = vNext - p;
        const V c = xp::cross(a, vNext - v);
        const T cLen = xp::length(c);
        if (cLen > T(0)) {  // an edge through the point spans no solid angle
            // The cosine first: its division runs beside the angle's instead of after it.
            const T term = xp::angle(cLen, xp::dot(a, aNext)) * (xp::dot(nn, c) / cLen);
            sum += term;
            absSum += xp::abs(term);
        }
        a = aNext;
        v = vNext;
    }
    const T scale = T(-0.5) * T(std::numbers::inv_pi);
    return {double(sum * scale), double(absSum * -scale)};
}

#if defined(__x86_64__)
// The double contour sum four edges at a time (AVX2, chosen at run time): each lane computes its
// edge's term with lambertContourIn<double>'s operations in its order, xp::angle's included, and the
// terms are added edge by edge as there, so the sums are the same bits. No FMA: it would round
// differently.
[[gnu::target("avx2")]] inline Lanes4 select4(Mask4 m, Lanes4 a, Lanes4 b) {
    return reinterpret_cast<Lanes4>((m & reinterpret_cast<Mask4>(a)) | (~m & reinterpret_cast<Mask4>(b)));
}

// xp::angle(y, x) in four lanes, for the lanes `fast` sets (den within [1e-290, 1e290], num >= 0:
// xp::angle's own test for its quotient-free path); the caller takes xp::angle for the others.
[[gnu::target("avx2")]] inline Lanes4 angle4(Lanes4 y, Lanes4 x, Mask4& fast) {
    const Lanes4 zero = {0.0, 0.0, 0.0, 0.0}, one = {1.0, 1.0, 1.0, 1.0};
    const Lanes4 ax = reinterpret_cast<Lanes4>(reinterpret_cast<Mask4>(x) & 0x7fffffffffffffffLL);
    const Mask4 steep = y > ax;
    const Lanes4 num = select4(steep, ax, y), den = select4(steep, y, ax);
    fast = (den >= 1e-290) & (den <= 1e290) & (num >= 0.0);
    Lanes4 k = zero;
    for (int j = 1; j <= 8; ++j) k += select4(num >= double(2 * j - 1) * 0.0625 * den, one, zero);
    const Lanes4 c = 0.125 * k;
    const Lanes4 t = (num - c * den) / (den + c * num);
    const Lanes4 z = t * t, z2 = z * z, z4 = z2 * z2;
    const Lanes4 series = ((-1.0 / 3 + z * (1.0 / 5)) + z2 * (-1.0 / 7 + z * (1.0 / 9))) +
                          z4 * ((-1.0 / 11 + z * (1.0 / 13)) + z2 * (-1.0 / 15));
    Lanes4 eighths;
    for (int l = 0; l < 4; ++l) eighths[l] = xp::kAtanEighths[size_t(k[l])];
    Lanes4 phi = eighths + (t + t * z * series);
    phi = select4(steep, (xp::kHalfPi - phi) + xp::kHalfPiLow, phi);
    phi = select4(x < 0.0, (2.0 * xp::kHalfPi - phi) + 2.0 * xp::kHalfPiLow, phi);
    return phi;
}

[[gnu::target("avx2")]] xp::Conditioned lambertContour4(const Vec3& point, const Vec3& normal,
                                                        std::span<const Vec3> polygon) {
    const size_t n = polygon.size();
    double sum = 0.0, absSum = 0.0;
    for (size_t first = 0; first < n; first += 4) {
        // a = v - p, b = next - p, e = next - v for edges first .. first + 3 (past the end: the last
        // edge again, left out of the sums).
        Lanes4 ax, ay, az, bx, by, bz, ex, ey, ez;
        for (size_t l = 0; l < 4; ++l) {
            const size_t k = std::min(first + l, n - 1);
            const Vec3& v = polygon[k];
            const Vec3& w = polygon[k + 1 < n ? k + 1 : 0];
            ax[l] = v.x - point.x;
            ay[l] = v.y - point.y;
            az[l] = v.z - point.z;
            bx[l] = w.x - point.x;
            by[l] = w.y - point.y;
            bz[l] = w.z - point.z;
            ex[l] = w.x - v.x;
            ey[l] = w.y - v.y;
            ez[l] = w.z - v.z;
        }
        const Lanes4 cx = ay * ez - az * ey, cy = az * ex - ax * ez, cz = ax * ey - ay * ex;
        const Lanes4 cLen = _mm256_sqrt_pd(cx * cx + cy * cy + cz * cz);
        const Lanes4 ab = ax * bx + ay * by + az * bz;
        const Lanes4 cosine = (normal.x * cx + normal.y * cy + normal.z * cz) / cLen;
        Mask4 fast;
        const Lanes4 term = angle4(cLen, ab, fast) * cosine;
        for (size_t l = 0; l < 4 && first + l < n; ++l) {
            if (!(cLen[l] > 0.0)) continue;  // an edge through the point spans no solid angle
            const double t = fast[l] ? term[l] : xp::angle(cLen[l], ab[l]) * cosine[l];
            sum += t;
            absSum += std::abs(t);
        }
    }
    const double scale = -0.5 * std::numbers::inv_pi;
    return {sum * scale, absSum * -scale};
}
#endif

// lambertContourIn<double>, in four lanes where the CPU has AVX2 (the same bits).
xp::Conditioned lambertContourDouble(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon) {
#if defined(__x86_64__)
    if (hasAvx2()) return lambertContour4(point, normal, polygon);
#endif
    return lambertContourIn<double>(point, normal, polygon);
}

}  // namespace

std::array<double, 2> detail::lambertContourScalar(const Vec3& point, const Vec3& normal,
                                                   std::span<const Vec3> polygon) {
    const xp::Conditioned c = lambertContourIn<double>(point, normal, polygon);
    return {c.value, c.absSum};
}

bool detail::lambertContourFourLanes(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                     std::array<double, 2>& out) {
#if defined(__x86_64__)
    if (!hasAvx2()) return false;
    const xp::Conditioned c = lambertContour4(point, normal, polygon);
    out = {c.value, c.absSum};
    return true;
#else
    (void)point, (void)normal, (void)polygon, (void)out;
    return false;
#endif
}

// Relative accuracy asked of a contour sum in each precision before the next is tried.
constexpr double kContourTarget = 1e-13;

double lambertContour(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon) {
    const xp::Conditioned d = lambertContourDouble(point, normal, polygon);
    if (d.accurateTo<double>(kContourTarget)) return d.value;
    const xp::Conditioned l = lambertContourIn<long double>(point, normal, polygon);
    if (l.accurateTo<long double>(kContourTarget)) return l.value;
    return lambertContourIn<xp::quad>(point, normal, polygon).value;
}

namespace {

// The contour sums over the pieces (and their absolute terms) into sum and absSum, where every vertex
// is on or above the receiver's tangent plane and the point strictly in front of the pieces' plane;
// false otherwise.
bool addContourSums(const Vec3& point, const Vec3& normal, std::span<const Vec3> vertices,
                    std::span<const uint32_t> start, const Vec3& polygonNormal, double margin, double& sum,
                    double& absSum) {
    if (vertices.empty() || start.size() < 2) return true;
    for (const Vec3& v : vertices)
        if (!(dot(normal, v - point) >= 0.0) || !(dot(polygonNormal, point - v) > margin)) return false;
    for (size_t k = 0; k + 1 < start.size(); ++k) {
        const xp::Conditioned c =
            lambertContourDouble(point, normal, vertices.subspan(start[k], start[k + 1] - start[k]));
        sum += c.value;
        absSum += c.absSum;
    }
    return true;
}

}  // namespace

bool lambertContourSum(const Vec3& point, const Vec3& normal, std::span<const Vec3> vertices,
                       std::span<const uint32_t> start, const Vec3& polygonNormal, double& value) {
    return lambertContourSum(point, normal, vertices, start, polygonNormal, onPolygonTolerance(vertices), value);
}

bool lambertContourSum(const Vec3& point, const Vec3& normal, std::span<const Vec3> vertices,
                       std::span<const uint32_t> start, const Vec3& polygonNormal, double margin, double& value) {
    double sum = 0.0, absSum = 0.0;
    if (!addContourSums(point, normal, vertices, start, polygonNormal, margin, sum, absSum)) return false;
    if (!xp::Conditioned{sum, absSum}.accurateTo<double>(kContourTarget)) return false;
    value = std::max(0.0, sum);
    return true;
}

bool lambertContourDifference(const Vec3& point, const Vec3& normal, std::span<const Vec3> whole,
                              std::span<const Vec3> vertices, std::span<const uint32_t> start,
                              const Vec3& polygonNormal, double& value) {
    return lambertContourDifference(point, normal, whole, vertices, start, polygonNormal,
                                    std::max(onPolygonTolerance(whole), onPolygonTolerance(vertices)), value);
}

bool lambertContourDifference(const Vec3& point, const Vec3& normal, std::span<const Vec3> whole,
                              std::span<const Vec3> vertices, std::span<const uint32_t> start,
                              const Vec3& polygonNormal, double margin, double& value) {
    const uint32_t one[2] = {0, uint32_t(whole.size())};
    double plus = 0.0, minus = 0.0, absSum = 0.0;
    if (!addContourSums(point, normal, whole, one, polygonNormal, margin, plus, absSum) ||
        !addContourSums(point, normal, vertices, start, polygonNormal, margin, minus, absSum))
        return false;
    if (!xp::Conditioned{plus - minus, absSum}.accurateTo<double>(kContourTarget)) return false;
    value = std::max(0.0, plus - minus);
    return true;
}

namespace {

// Below this sine between the receiver's normal and the polygon's, a polygon through the point lies in
// the receiver's tangent plane: nothing of it is above the horizon.
constexpr double kTangentPlaneSine = 1e-12;

// lim F(p + ηm -> P), η -> 0+, for p on P (within `tolerance`), m the unit direction in the receiver's
// tangent plane towards P's front. The contour sum from p after clipping P to the receiver's upper half
// space, with each vertex at p replaced by the direction it has from p + ηm in the limit, -m (an edge
// through p is split there first): atan2(|a×b|, a·b) and the direction of a×b depend only on the
// directions of a and b, so the sum is the limit itself, with no small η to lose digits to.
double onPolygonLimit(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                      const Vec3& polygonNormal, double tolerance) {
    Vec3 m = polygonNormal - dot(normal, polygonNormal) * normal;
    const double sine = length(m);
    if (sine <= kTangentPlaneSine) return 0.0;
    m /= sine;
    const Vec3 p = point - dot(polygonNormal, point - polygon[0]) * polygonNormal;  // onto P's plane
    const std::vector<Vec3> kept = clipToHalfSpace(polygon, p, normal, tolerance);
    if (kept.size() < 3) return 0.0;
    std::vector<Vec3> a;
    a.reserve(kept.size() + 2);
    const size_t n = kept.size();
    for (size_t k = 0; k < n; ++k) {
        const Vec3 v = kept[k] - p, w = kept[(k + 1) % n] - p;
        const bool atP = length(v) <= tolerance;
        a.push_back(atP ? -m : v);
        if (!atP && length(w) > tolerance && pointSegmentDistance(p, kept[k], kept[(k + 1) % n]) <= tolerance)
            a.push_back(-m);
    }
    double sum = 0.0;
    for (size_t k = 0; k < a.size(); ++k) {
        const Vec3& u = a[k];
        const Vec3& w = a[(k + 1) % a.size()];
        const Vec3 c = cross(u, w);
        const double cLen = length(c);
        if (cLen > 0.0) sum += std::atan2(cLen, dot(u, w)) * dot(normal, c) / cLen;
    }
    return std::max(0.0, -0.5 * kInvPi * sum);
}

}  // namespace

namespace {

// pointToPolygonFormFactor with the polygon's on-polygon tolerance given, and its bounding sphere where
// known (null: found here when needed, as a clipped polygon's always is).
double pointFactor(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon, const Vec3& polygonNormal,
                   double tolerance, const BoundingSphere* polygonSphere) {
    // A point on the polygon (its plane and its outline, within onPolygonTolerance: on an edge, at a
    // vertex, or inside it) gets the limit from the polygon's front side along the receiver's tangent
    // plane, where F is continuous: the value a receiving surface has just beside the edge (1/2 at the
    // foot of a perpendicular wall, (1 + cos φ)/2 on the common edge of a hinge of included angle φ).
    // At the point itself the polygon is seen edge-on and F is 0, but the contour sum there is 0/0, and
    // an offset along the normal (the eye of the point methods) gives 0 or 1/2 at a perpendicular wall
    // depending on the rounding of its coordinates. Otherwise the point must be strictly in front of the
    // polygon's plane; on the plane every cosθ_q is 0.
    const double h = dot(polygonNormal, point - polygon[0]);
    if (std::abs(h) <= tolerance && pointPolygonDistance(point, polygon, polygonNormal) <= tolerance)
        return onPolygonLimit(point, normal, polygon, polygonNormal, tolerance);
    if (h <= 0.0) return 0.0;
    SmallPolygon buffer;
    bool clipped = false;
    if (!clipAbove(polygon, point, normal, buffer, clipped)) return 0.0;
    const std::span<const Vec3> visible = clipped ? buffer.view() : polygon;
    const BoundingSphere sphere = clipped || !polygonSphere ? vertexBoundingSphere(visible) : *polygonSphere;
    const double distance = length(sphere.centre - point);
    if (distance > kFarRatio * sphere.radius) {
        const int order = gaussOrderForSeparation((distance - sphere.radius) / sphere.radius);
        return kernelQuadrature(point, normal, visible, polygonNormal, order);
    }
    return std::max(0.0, lambertContour(point, normal, visible));
}

}  // namespace

double pointToPolygonFormFactor(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                const Vec3& polygonNormal) {
    if (polygon.size() < 3) return 0.0;
    return pointFactor(point, normal, polygon, polygonNormal, onPolygonTolerance(polygon), nullptr);
}

PointFactorTarget::PointFactorTarget(std::span<const Vec3> polygon, const Vec3& polygonNormal)
    : polygon_(polygon), normal_(polygonNormal) {
    if (polygon.size() < 3) return;
    tolerance_ = onPolygonTolerance(polygon);
    sphere_ = vertexBoundingSphere(polygon);
}

double PointFactorTarget::operator()(const Vec3& point, const Vec3& normal) const {
    if (polygon_.size() < 3) return 0.0;
    return pointFactor(point, normal, polygon_, normal_, tolerance_, &sphere_);
}

double pointToPolygonQuadrature(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                const Vec3& polygonNormal, int order) {
    if (polygon.size() < 3) return 0.0;
    if (dot(polygonNormal, point - polygon[0]) <= 0.0) return 0.0;
    SmallPolygon buffer;
    bool clipped = false;
    if (!clipAbove(polygon, point, normal, buffer, clipped)) return 0.0;
    return kernelQuadrature(point, normal, clipped ? buffer.view() : polygon, polygonNormal, order);
}

}  // namespace ff
