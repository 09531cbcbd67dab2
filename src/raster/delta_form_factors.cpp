// Delta form factors (Cohen & Greenberg 1985, exact variant; see the header).
//
// Corner functions, receiver dA at the origin with normal +z, kernel cosθ_p cosθ_q / (π r²):
//   parallel, rectangle [0,x] × [0,y] at z = 1: the kernel is 1 / (π (1 + ξ² + η²)²), and
//     S(x, y) = 1/(2π) [ x/√(1+x²) atan(y/√(1+x²)) + y/√(1+y²) atan(x/√(1+y²)) ]    (Howell B-3)
//   perpendicular, rectangle in the plane y' = 1, s ∈ [0,x] across, z ∈ [0,h] along the normal: the
//   kernel is z / (π (1 + s² + z²)²); integrating z first gives (1/2π)(1/(1+s²) − 1/(1+s²+h²)), then s:
//     P(x, h) = 1/(2π) [ atan x − atan(x/c)/c ],  c = √(1 + h²)       (reference.md 1.7, a = h, b = x)
// A pixel's weight is the four-corner difference of S or P at its boundary nodes, so a face's weights
// sum to the corner values at the face's own corners. In P the atan x term cancels between the two
// rows of a pixel, so the side weights difference only Q(x, h) = atan(x/c)/c.
#include "raster/delta_form_factors.h"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <tuple>

#include "core/error.h"

namespace ff {
namespace {

using Real = long double;
constexpr Real kInvTwoPi = 1.0L / (2.0L * std::numbers::pi_v<long double>);

Real parallelCorner(Real x, Real y) {
    const Real cx = sqrtl(1.0L + x * x), cy = sqrtl(1.0L + y * y);
    return kInvTwoPi * (x / cx * atanl(y / cx) + y / cy * atanl(x / cy));
}

// The t-dependent part of P: P(x, h) = atan(x)/(2π) + sideNode(x, h).
Real sideNode(Real x, Real h) {
    const Real c = sqrtl(1.0L + h * h);
    return -kInvTwoPi * (atanl(x / c) / c);
}

template <class Corner>
Real fourCorner(Corner g, Real s0, Real s1, Real t0, Real t1) {
    return (g(s1, t1) - g(s0, t1)) - (g(s1, t0) - g(s0, t0));
}

enum class FaceKind { Parallel, Perpendicular };

FaceKind faceKind(const FaceRect& f) {
    if (f.forward.x == 0.0 && f.forward.y == 0.0 && f.forward.z == 1.0) return FaceKind::Parallel;
    FF_CHECK(f.forward.z, ==, 0.0);
    FF_CHECK(f.up.z, ==, 1.0);
    FF_CHECK(f.tMin, >=, 0.0);
    return FaceKind::Perpendicular;
}

// Exact weights of one face, face-local row-major (row 0 = t minimal). Node values g(s_i, t_j) are
// evaluated once per pixel corner; g is odd in s (and in t for a t-range symmetric about 0) and the
// nodes are exactly antisymmetric (faceS), so only one half (quarter) is evaluated and the rest
// mirrored: mirrored pixels get bit-identical weights.
std::vector<double> exactFaceWeights(const FaceRect& face) {
    const FaceKind kind = faceKind(face);
    const int w = face.width, h = face.height;
    const size_t stride = static_cast<size_t>(w) + 1;
    std::vector<Real> s(stride), t(static_cast<size_t>(h) + 1);
    for (int i = 0; i <= w; ++i) s[static_cast<size_t>(i)] = faceS(face, i);
    for (int j = 0; j <= h; ++j) t[static_cast<size_t>(j)] = faceT(face, j);
    const bool oddInT = kind == FaceKind::Parallel && face.tMin == -face.tMax;

    std::vector<Real> g(stride * t.size());
    auto node = [&](int i, int j) -> Real& { return g[static_cast<size_t>(j) * stride + static_cast<size_t>(i)]; };
    for (int j = 0; j <= h; ++j) {
        if (oddInT && 2 * j < h) continue;
        const Real tj = t[static_cast<size_t>(j)];
        for (int i = 0; i <= w; ++i) {
            if (2 * i < w) continue;
            const Real si = s[static_cast<size_t>(i)];
            node(i, j) = kind == FaceKind::Parallel ? parallelCorner(si, tj) : sideNode(si, tj);
        }
        for (int i = 0; 2 * i < w; ++i) node(i, j) = -node(w - i, j);
    }
    if (oddInT) {
        for (int j = 0; 2 * j < h; ++j)
            for (int i = 0; i <= w; ++i) node(i, j) = -node(i, h - j);
    }

    std::vector<double> weights(static_cast<size_t>(w) * static_cast<size_t>(h));
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
            const Real d = (node(i + 1, j + 1) - node(i, j + 1)) - (node(i + 1, j) - node(i, j));
            const double weight = static_cast<double>(d);
            FF_CHECK(weight, >, 0.0);
            weights[static_cast<size_t>(j) * static_cast<size_t>(w) + static_cast<size_t>(i)] = weight;
        }
    }
    return weights;
}

std::vector<double> centrePointFaceWeights(const FaceRect& face) {
    const FaceKind kind = faceKind(face);
    const int w = face.width, h = face.height;
    const double area = (2.0 * face.sMax / w) * ((face.tMax - face.tMin) / h);
    std::vector<double> weights(static_cast<size_t>(w) * static_cast<size_t>(h));
    for (int j = 0; j < h; ++j) {
        const double t = faceT(face, j + 0.5);
        for (int i = 0; i < w; ++i) {
            const double s = faceS(face, i + 0.5);
            weights[static_cast<size_t>(j) * static_cast<size_t>(w) + static_cast<size_t>(i)] =
                kind == FaceKind::Parallel ? deltaFormFactorTop(s, t, area) : deltaFormFactorSide(s, t, area);
        }
    }
    return weights;
}

bool sameShape(const FaceRect& a, const FaceRect& b) {
    return a.width == b.width && a.height == b.height && a.sMax == b.sMax && a.tMin == b.tMin && a.tMax == b.tMax &&
           faceKind(a) == faceKind(b);
}

}  // namespace

double parallelCornerFactor(double x, double y) { return static_cast<double>(parallelCorner(x, y)); }

double perpendicularCornerFactor(double x, double h) {
    const Real xl = x;
    return static_cast<double>(kInvTwoPi * atanl(xl) + sideNode(xl, h));
}

double parallelRectangleFactor(double s0, double s1, double t0, double t1) {
    return static_cast<double>(fourCorner(parallelCorner, s0, s1, t0, t1));
}

double perpendicularRectangleFactor(double s0, double s1, double t0, double t1) {
    FF_CHECK(t0, >=, 0.0);
    return static_cast<double>(fourCorner(sideNode, s0, s1, t0, t1));
}

double deltaFormFactorTop(double s, double t, double area) {
    const double r2 = s * s + t * t + 1.0;
    return area / (std::numbers::pi * r2 * r2);
}

double deltaFormFactorSide(double s, double t, double area) {
    const double r2 = s * s + t * t + 1.0;
    return t * area / (std::numbers::pi * r2 * r2);
}

DeltaFormFactorTable DeltaFormFactorTable::build(const ItemBufferLayout& layout, DeltaRule rule) {
    FF_CHECK(layout.width, >, 0);
    FF_CHECK(layout.height, >, 0);
    DeltaFormFactorTable table;
    table.layout = layout;
    table.rule = rule;
    table.weights.assign(static_cast<size_t>(layout.width) * static_cast<size_t>(layout.height), 0.0);

    // The four hemicube sides have one shape: their weights are computed once.
    std::vector<std::pair<const FaceRect*, std::vector<double>>> done;
    for (const FaceRect& face : layout.faces) {
        FF_CHECK(face.x0, >=, 0);
        FF_CHECK(face.y0, >=, 0);
        FF_CHECK(face.x0 + face.width, <=, layout.width);
        FF_CHECK(face.y0 + face.height, <=, layout.height);
        const std::vector<double>* faceWeights = nullptr;
        for (const auto& [shape, weights] : done)
            if (sameShape(*shape, face)) faceWeights = &weights;
        if (!faceWeights) {
            done.emplace_back(&face, rule == DeltaRule::Exact ? exactFaceWeights(face) : centrePointFaceWeights(face));
            faceWeights = &done.back().second;
        }
        for (int j = 0; j < face.height; ++j) {
            const size_t src = static_cast<size_t>(j) * static_cast<size_t>(face.width);
            const size_t dst =
                static_cast<size_t>(face.y0 + j) * static_cast<size_t>(layout.width) + static_cast<size_t>(face.x0);
            for (int i = 0; i < face.width; ++i)
                table.weights[dst + static_cast<size_t>(i)] = (*faceWeights)[src + static_cast<size_t>(i)];
        }
    }
    Real total = 0.0L;
    for (double w : table.weights) total += w;
    table.total = static_cast<double>(total);
    const size_t width = static_cast<size_t>(layout.width);
    table.rowPrefix.assign((width + 1) * static_cast<size_t>(layout.height), 0.0);
    for (size_t y = 0; y < static_cast<size_t>(layout.height); ++y) {
        Real running = 0.0L;
        for (size_t x = 0; x < width; ++x) {
            running += table.weights[y * width + x];
            table.rowPrefix[y * (width + 1) + x + 1] = static_cast<double>(running);
        }
    }
    return table;
}

const DeltaFormFactorTable& cachedTable(const ItemBufferLayout& layout, DeltaRule rule) {
    using Key = std::tuple<ProjectionMethod, int, double, DeltaRule>;
    struct Entry {
        std::once_flag once;
        DeltaFormFactorTable table;
    };
    static std::mutex mutex;
    static std::map<Key, std::unique_ptr<Entry>> entries;

    // The key names the layout only if it is the canonical one for its parameters.
    const ItemBufferLayout canonical = layout.method == ProjectionMethod::Hemicube
                                           ? ItemBufferLayout::hemicube(layout.resolution)
                                           : ItemBufferLayout::plane(layout.resolution, layout.planeHalfWidth);
    FF_CHECK(layout.width, ==, canonical.width);
    FF_CHECK(layout.height, ==, canonical.height);
    FF_CHECK(layout.faces.size(), ==, canonical.faces.size());

    Entry* entry = nullptr;
    {
        const std::lock_guard<std::mutex> lock(mutex);
        const double halfWidth = layout.method == ProjectionMethod::Plane ? layout.planeHalfWidth : 0.0;
        std::unique_ptr<Entry>& slot = entries[Key{layout.method, layout.resolution, halfWidth, rule}];
        if (!slot) slot = std::make_unique<Entry>();
        entry = slot.get();
    }
    // Built outside the map's lock, so a large table does not block lookups of others.
    std::call_once(entry->once, [&] { entry->table = DeltaFormFactorTable::build(canonical, rule); });
    return entry->table;
}

}  // namespace ff
