#include "core/quadrature.h"

#include <array>
#include <cmath>
#include <mutex>
#include <numbers>

#include "core/error.h"
#include "core/polygon.h"

namespace ff {

namespace {

// Legendre P_n(x) and its derivative by the three-term recurrence.
void legendre(int n, double x, double& p, double& dp) {
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    p = n == 0 ? 1.0 : p1;
    dp = n * (x * p1 - p0) / (x * x - 1.0);
}

GaussRule computeGaussLegendre(int n) {
    // Newton iteration on P_n from the usual cosine initial guesses; converges to machine
    // precision in a few steps for every n we use.
    GaussRule r;
    r.nodes.resize(n);
    r.weights.resize(n);
    for (int i = 0; i < (n + 1) / 2; ++i) {
        double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
        double p = 0.0, dp = 0.0;
        for (int iter = 0; iter < 100; ++iter) {
            legendre(n, x, p, dp);
            const double dx = p / dp;
            x -= dx;
            if (std::abs(dx) <= 1e-16) break;
        }
        legendre(n, x, p, dp);
        const double w = 2.0 / ((1.0 - x * x) * dp * dp);
        r.nodes[i] = -x;
        r.nodes[n - 1 - i] = x;
        r.weights[i] = w;
        r.weights[n - 1 - i] = w;
    }
    if (n % 2 == 1) r.nodes[n / 2] = 0.0;
    return r;
}

constexpr int kMaxGaussOrder = 256;

}  // namespace

const GaussRule& gaussLegendre(int n) {
    FF_CHECK(n, >=, 1);
    FF_CHECK(n, <=, kMaxGaussOrder);
    // Each order on first use: computing all 256 up front (Newton on every node) cost ~50 ms at start-up,
    // five times View3D's whole run on a 96-patch room.
    static std::array<std::once_flag, kMaxGaussOrder + 1> once;
    static std::array<GaussRule, kMaxGaussOrder + 1> rules;
    std::call_once(once[size_t(n)], [n] { rules[size_t(n)] = computeGaussLegendre(n); });
    return rules[size_t(n)];
}

bool isConvexQuad(std::span<const Vec3> q, const Vec3& normal) {
    if (q.size() != 4) return false;
    for (size_t k = 0; k < 4; ++k) {
        const Vec3 a = q[(k + 1) % 4] - q[k], b = q[(k + 2) % 4] - q[(k + 1) % 4];
        if (dot(cross(a, b), normal) <= 0.0) return false;
    }
    return true;
}

void polygonQuadrature(std::span<const Vec3> polygon, const Vec3& normal, int order,
                       std::vector<AreaSample>& out) {
    const GaussRule& g = gaussLegendre(order);
    if (polygon.size() < 3) return;
    if (isConvexQuad(polygon, normal)) {
        // x(u,v) = bilinear interpolation of the corners, u,v in [0,1]; |J| = |x_u x x_v|.
        const Vec3 p0 = polygon[0], p1 = polygon[1], p2 = polygon[2], p3 = polygon[3];
        for (int i = 0; i < order; ++i) {
            const double u = 0.5 * (g.nodes[i] + 1.0), wu = 0.5 * g.weights[i];
            for (int j = 0; j < order; ++j) {
                const double v = 0.5 * (g.nodes[j] + 1.0), wv = 0.5 * g.weights[j];
                const Vec3 xu = (1.0 - v) * (p1 - p0) + v * (p2 - p3);
                const Vec3 xv = (1.0 - u) * (p3 - p0) + u * (p2 - p1);
                const Vec3 x = p0 + u * (p1 - p0) + v * (p3 - p0) + u * v * (p0 - p1 + p2 - p3);
                out.push_back({x, wu * wv * length(cross(xu, xv))});
            }
        }
        return;
    }
    const Vec3 o = polygon[0];
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
        const Vec3 a = polygon[k] - o, b = polygon[k + 1] - o;
        const double twiceArea = dot(cross(a, b), normal);  // signed: concave fans subtract
        if (twiceArea == 0.0) continue;
        // Collapsed square: x = o + u((1-w) a + w b), |J| = u * twiceArea.
        for (int i = 0; i < order; ++i) {
            const double u = 0.5 * (g.nodes[i] + 1.0), wu = 0.5 * g.weights[i];
            for (int j = 0; j < order; ++j) {
                const double w = 0.5 * (g.nodes[j] + 1.0), ww = 0.5 * g.weights[j];
                out.push_back({o + u * ((1.0 - w) * a + w * b), wu * ww * u * twiceArea});
            }
        }
    }
}

void parallelogramQuadrature(const Vec3& origin, const Vec3& e1, const Vec3& e2, int order,
                             std::vector<AreaSample>& out) {
    const GaussRule& g = gaussLegendre(order);
    const double area = length(cross(e1, e2));
    for (int i = 0; i < order; ++i) {
        const double u = 0.5 * (g.nodes[i] + 1.0), wu = 0.5 * g.weights[i] * area;
        const Vec3 x = origin + u * e1;
        for (int j = 0; j < order; ++j) out.push_back({x + (0.5 * (g.nodes[j] + 1.0)) * e2, wu * 0.5 * g.weights[j]});
    }
}

void polygonMidpointSamples(std::span<const Vec3> polygon, const Vec3& normal, int order,
                            std::vector<AreaSample>& out) {
    FF_CHECK(order, >=, 1);
    if (polygon.size() < 3) return;
    const double h = 1.0 / double(order);
    if (isConvexQuad(polygon, normal)) {
        const Vec3 p0 = polygon[0], p1 = polygon[1], p2 = polygon[2], p3 = polygon[3];
        for (int i = 0; i < order; ++i) {
            const double u = (double(i) + 0.5) * h;
            for (int j = 0; j < order; ++j) {
                const double v = (double(j) + 0.5) * h;
                const Vec3 xu = (1.0 - v) * (p1 - p0) + v * (p2 - p3);
                const Vec3 xv = (1.0 - u) * (p3 - p0) + u * (p2 - p1);
                const Vec3 x = p0 + u * (p1 - p0) + v * (p3 - p0) + u * v * (p0 - p1 + p2 - p3);
                out.push_back({x, h * h * length(cross(xu, xv))});
            }
        }
        return;
    }
    for (const auto& t : triangulatePolygon(polygon, normal)) {
        const Vec3 o = polygon[size_t(t[0])];
        const Vec3 a = polygon[size_t(t[1])] - o, b = polygon[size_t(t[2])] - o;
        const double twiceArea = length(cross(a, b));
        // Collapsed square: x = o + u((1-w) a + w b), |J| = u * twiceArea.
        for (int i = 0; i < order; ++i) {
            const double u = (double(i) + 0.5) * h;
            for (int j = 0; j < order; ++j) {
                const double w = (double(j) + 0.5) * h;
                out.push_back({o + u * ((1.0 - w) * a + w * b), h * h * u * twiceArea});
            }
        }
    }
}

}  // namespace ff
