// Congruent pairs (docs/adaptive.md): two obstructed pairs whose patches and candidate blockers map
// onto each other's by one rigid motion or reflection integrate the same visible point factor over
// congruent viewpoint polygons, so one is computed and the other takes its value and bound; so do two
// unobstructed pairs that come to the closed form, without blockers. Symmetric rooms are full of them:
// the L-shaped room of IEA Task 22's test 4 has 14 obstructed pairs in 6 classes, View3D's facet.vs3
// 15 in 5, a block centred in a meshed cube room has the cube's 48 symmetries. A pair whose blockers
// map but whose closed solids or plane ids differ takes the same value too: those only choose how
// F_vis is computed, not what it is.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <glm/mat3x3.hpp>
#include <numeric>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "analytic/adaptive_pair_store.h"
#include "core/parallel_rows.h"

namespace ff::adaptive_detail {

namespace {

// Congruent within this many length tolerances (1e-12 of the scene's size each): the images of
// vertices under the motion carry rounding of a few ulps of the coordinates, far below it, and
// patches that far apart change no entry by more than ~1e-11 relative.
constexpr double kMatchTolerances = 16.0;
// Units of the signature's quantities: lengths in 1e5 length tolerances (1e-7 of the scene's size),
// cosines in 1e-9. Two congruent pairs' quantities differ by rounding, ~1e-15 relative, so they share
// a bin except where one lies that close to a bin's edge (then both are computed).
constexpr double kSignatureLengthUnits = 1e5;
constexpr double kSignatureCosineUnit = 1e-9;
// Representatives a pair is compared with within one signature bin before it becomes one itself.
constexpr size_t kRepresentativesPerBin = 4;
// Fewer pairs than this are classed on the calling thread: a signature and a comparison
// take a few µs, and a helper thread started for them delays the next pass's (the office zone model's
// 25 pairs: 7.6 ms start to exit with the helper, 5.9 ms without).
constexpr size_t kPairsForThreads = 4096;

uint64_t mix(uint64_t h, uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    return h * 0xBF58476D1CE4E5B9ull;
}

uint64_t quantised(double v, double unit) {
    return std::bit_cast<uint64_t>(int64_t(std::llround(v / unit)));
}

// What a rigid motion or a reflection leaves unchanged about pair (i, j) and its candidate blockers,
// hashed; the same whichever of i and j comes first.
uint64_t signatureOf(const PairContext& ctx, size_t i, size_t j, std::span<const uint32_t> candidates) {
    const auto& p = ctx.scene.patches;
    const Patch &a = p[i], &b = p[j];
    const double unit = kSignatureLengthUnits * ctx.lengthTolerance, area = unit * unit;
    const Vec3 d = b.centroid - a.centroid;
    const double ha = dot(a.normal, d), hb = -dot(b.normal, d);
    double distances = 0.0, products = 0.0, areas = 0.0;
    uint64_t vertices = 0;
    for (uint32_t k : candidates) {
        const double da = length(p[k].centroid - a.centroid), db = length(p[k].centroid - b.centroid);
        distances += da + db;
        products += da * db;
        areas += p[k].area;
        vertices += p[k].vertices.size();
    }
    uint64_t h = mix(0, std::min(a.vertices.size(), b.vertices.size()));
    h = mix(h, std::max(a.vertices.size(), b.vertices.size()));
    h = mix(h, candidates.size());
    h = mix(h, vertices);
    h = mix(h, quantised(std::min(a.area, b.area), area));
    h = mix(h, quantised(std::max(a.area, b.area), area));
    h = mix(h, quantised(length(d), unit));
    h = mix(h, quantised(dot(a.normal, b.normal), kSignatureCosineUnit));
    h = mix(h, quantised(std::min(ha, hb), unit));
    h = mix(h, quantised(std::max(ha, hb), unit));
    h = mix(h, quantised(distances, unit));
    h = mix(h, quantised(products, area));
    return mix(h, quantised(areas, area));
}

// x -> to + r (x - from).
struct Motion {
    glm::dmat3 r{1.0};
    Vec3 from{0.0}, to{0.0};
    Vec3 operator()(const Vec3& x) const { return to + r * (x - from); }
};

// Whether the motion maps polygon a's vertex cycle onto b's (either way round, from any vertex).
bool polygonsMatch(const Motion& t, std::span<const Vec3> a, std::span<const Vec3> b, double tolerance2) {
    const size_t n = a.size();
    if (b.size() != n) return false;
    auto near = [&](const Vec3& u, const Vec3& v) { return dot(u - v, u - v) <= tolerance2; };
    const Vec3 first = t(a[0]);
    for (size_t start = 0; start < n; ++start) {
        if (!near(first, b[start])) continue;
        for (size_t step : {size_t(1), n - 1}) {
            bool all = true;
            for (size_t k = 1; k < n && all; ++k) all = near(t(a[k]), b[(start + k * step) % n]);
            if (all) return true;
        }
    }
    return false;
}

// One side of a comparison: a pair's two patches, in the order they are matched, and its blockers.
struct PairSide {
    const Patch* first;
    const Patch* second;
    std::span<const uint32_t> blockers;
};

// The directions in first's plane that fix a frame of the pair: towards the second patch's centroid
// where that is off first's normal, else towards each of first's vertices farthest from its centroid
// (a square has four: whichever the motion maps onto).
void frameDirections(const PairSide& s, std::vector<Vec3>& out) {
    out.clear();
    const Vec3 n = s.first->normal, c = s.first->centroid;
    auto inPlane = [&](const Vec3& v) { return v - dot(v, n) * n; };
    const Vec3 d = s.second->centroid - c;
    const Vec3 u = inPlane(d);
    if (dot(u, u) > 1e-12 * dot(d, d)) {
        out.push_back(normalize(u));
        return;
    }
    double farthest = 0.0;
    for (const Vec3& v : s.first->vertices) farthest = std::max(farthest, dot(inPlane(v - c), inPlane(v - c)));
    for (const Vec3& v : s.first->vertices) {
        const Vec3 w = inPlane(v - c);
        if (dot(w, w) >= (1.0 - 1e-9) * farthest && farthest > 0.0) out.push_back(w / std::sqrt(dot(w, w)));
    }
}

// Whether some rigid motion or reflection maps a's patches and blockers onto b's (each blocker onto a
// distinct one), tried through the frames fixed by a's first direction and each of b's.
bool sidesMatch(const PairContext& ctx, const PairSide& a, const PairSide& b, std::vector<Vec3>& da,
                std::vector<Vec3>& db, std::vector<uint8_t>& used) {
    const auto& p = ctx.scene.patches;
    const double tolerance = kMatchTolerances * ctx.lengthTolerance, tolerance2 = tolerance * tolerance;
    if (a.blockers.size() != b.blockers.size() || a.first->vertices.size() != b.first->vertices.size() ||
        a.second->vertices.size() != b.second->vertices.size() ||
        std::abs(a.first->area - b.first->area) > tolerance * (a.first->radius + b.first->radius))
        return false;
    frameDirections(a, da);
    frameDirections(b, db);
    if (da.empty() || db.size() != da.size()) return false;
    const Vec3 n = a.first->normal, e1 = da.front(), e2 = cross(n, e1);
    const glm::dmat3 fa(e1, e2, n);
    for (const Vec3& f1 : db) {
        for (double mirror : {1.0, -1.0}) {
            Motion t;
            t.r = glm::dmat3(f1, mirror * cross(b.first->normal, f1), b.first->normal) * glm::transpose(fa);
            t.from = a.first->centroid;
            t.to = b.first->centroid;
            const Vec3 nb = t.r * a.second->normal - b.second->normal;
            if (dot(nb, nb) > 1e-18) continue;
            if (!polygonsMatch(t, a.first->vertices, b.first->vertices, tolerance2) ||
                !polygonsMatch(t, a.second->vertices, b.second->vertices, tolerance2))
                continue;
            used.assign(b.blockers.size(), 0);
            bool all = true;
            for (size_t k = 0; k < a.blockers.size() && all; ++k) {
                const Patch& x = p[a.blockers[k]];
                const Vec3 c = t(x.centroid);
                all = false;
                for (size_t m = 0; m < b.blockers.size() && !all; ++m) {
                    const Patch& y = p[b.blockers[m]];
                    if (used[m] || dot(c - y.centroid, c - y.centroid) > tolerance2 ||
                        !polygonsMatch(t, x.vertices, y.vertices, tolerance2))
                        continue;
                    used[m] = 1;
                    all = true;
                }
            }
            if (all) return true;
        }
    }
    return false;
}

}  // namespace

CongruentPairs congruentPairs(const PairContext& ctx, std::span<const ObstructedPair> pairs, bool withBlockers,
                              int threads, bool enabled) {
    const size_t n = pairs.size();
    CongruentPairs out;
    out.representative.resize(n);
    std::iota(out.representative.begin(), out.representative.end(), uint32_t(0));
    if (n < 2 || (withBlockers && !ctx.culler) || !enabled) {
        out.computed = out.representative;
        return out;
    }
    if (n < kPairsForThreads) threads = 1;
    std::vector<std::pair<uint64_t, uint32_t>> keys(n);
    forEachRowParallel(n, threads, {}, [&](size_t k) {
        thread_local std::vector<uint32_t> candidates;
        const ObstructedPair& pair = pairs[k];
        candidates.clear();
        if (withBlockers) ctx.culler->candidateBlockers(pair.i, pair.j, candidates);
        keys[k] = {signatureOf(ctx, pair.i, pair.j, candidates), uint32_t(k)};
    });
    std::sort(keys.begin(), keys.end());
    // Bins of two or more, compared in pair order within each: the result does not depend on threads.
    std::vector<std::array<size_t, 2>> bins;
    for (size_t a = 0; a < n;) {
        size_t b = a + 1;
        while (b < n && keys[b].first == keys[a].first) ++b;
        if (b - a >= 2) bins.push_back({a, b});
        a = b;
    }
    forEachRowParallel(bins.size(), threads, {}, [&](size_t bin) {
        const auto [begin, end] = bins[bin];
        std::vector<std::vector<uint32_t>> representatives;  // their candidates
        std::vector<uint32_t> representativeOf;
        std::vector<uint32_t> candidates;
        std::vector<Vec3> da, db;
        std::vector<uint8_t> used;
        const auto& p = ctx.scene.patches;
        for (size_t e = begin; e < end; ++e) {
            const uint32_t k = keys[e].second;
            const ObstructedPair& pair = pairs[k];
            candidates.clear();
            if (withBlockers) ctx.culler->candidateBlockers(pair.i, pair.j, candidates);
            bool found = false;
            for (size_t r = 0; r < representatives.size() && !found; ++r) {
                const ObstructedPair& rp = pairs[representativeOf[r]];
                const PairSide a{&p[rp.i], &p[rp.j], representatives[r]};
                found = sidesMatch(ctx, a, {&p[pair.i], &p[pair.j], candidates}, da, db, used) ||
                        sidesMatch(ctx, a, {&p[pair.j], &p[pair.i], candidates}, da, db, used);
                if (found) out.representative[k] = representativeOf[r];
            }
            if (!found && representatives.size() < kRepresentativesPerBin) {
                representatives.push_back(candidates);
                representativeOf.push_back(k);
            }
        }
    });
    for (uint32_t k = 0; k < n; ++k)
        if (out.representative[k] == k) out.computed.push_back(k);
    return out;
}

size_t copyFromRepresentatives(const CongruentPairs& classes, std::span<const ObstructedPair> pairs, PairStore& store) {
    size_t copied = 0;
    for (size_t k = 0; k < pairs.size(); ++k) {
        const uint32_t r = classes.representative[k];
        if (r == k) continue;
        const ObstructedPair &from = pairs[r], &to = pairs[k];
        store.set(to.i, to.j, to.slot, store.g(from.i, from.j, from.slot), store.bound(from.i, from.j, from.slot));
        ++copied;
    }
    return copied;
}

}  // namespace ff::adaptive_detail
