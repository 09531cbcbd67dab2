#include "core/city_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "core/error.h"

namespace ff {
namespace {

// splitmix64 (Steele, Lea, Flood 2014): the same 64 bits on every machine and standard library.
uint64_t splitmix64(uint64_t& state) {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// Facets along a length for facet size s: max(1, round(length / s)), capped far above any count a
// scene of at most a few million patches needs (so the bisection's small trial sizes cannot overflow).
int64_t cuts(double length, double s) {
    const double q = std::floor(length / s + 0.5);
    return q < 1.0 ? 1 : q > 1e7 ? int64_t{10000000} : static_cast<int64_t>(q);
}

struct Trial {
    int64_t streetCuts, blockCuts, patches;
};

// The patch count of a blocksX x blocksY city at facet size s.
Trial countAt(const CityOptions& o, const std::vector<double>& heights, int blocksX, int blocksY, double s) {
    const int64_t ms = cuts(o.street, s), mb = cuts(o.block, s);
    const int64_t nx = (blocksX + 1) * ms + blocksX * mb, ny = (blocksY + 1) * ms + blocksY * mb;
    int64_t storeys = 0;
    for (size_t k = 0; k < static_cast<size_t>(blocksX) * static_cast<size_t>(blocksY); ++k)
        storeys += cuts(heights[k], s);
    return {ms, mb, nx * ny + 4 * mb * storeys};
}

struct Fit {
    double facet;  // facet size
    Trial trial;
    int64_t fewest;  // the count with one facet per face
};

// The facet size whose count is closest to `target` (the count falls as the size grows; a tie goes
// to the finer one).
Fit fitFacetSize(const CityOptions& o, const std::vector<double>& heights, int blocksX, int blocksY, int64_t target) {
    double tallest = 0.0;
    for (size_t k = 0; k < static_cast<size_t>(blocksX) * static_cast<size_t>(blocksY); ++k)
        tallest = std::max(tallest, heights[k]);
    double coarse = 2.0 * std::max({o.street, o.block, tallest});  // one facet per face
    const Trial fewest = countAt(o, heights, blocksX, blocksY, coarse);
    if (fewest.patches >= target) return {coarse, fewest, fewest.patches};
    const double sx = blocksX * o.block + (blocksX + 1) * o.street, sy = blocksY * o.block + (blocksY + 1) * o.street;
    const double area = sx * sy + 4.0 * blocksX * blocksY * o.block * tallest;
    // The count is about area / s^2: bracket the size around that guess, then halve the bracket until
    // it is a 1e-9 of the size (which it is on the steps' scale: a step moves the count by a few
    // patches at least, and neighbouring steps are far more than that apart).
    const double guess = std::sqrt(area / static_cast<double>(target));
    double fine = 0.5 * guess;
    for (int k = 0; k < 200 && countAt(o, heights, blocksX, blocksY, fine).patches < target; ++k) fine *= 0.5;
    if (2.0 * guess < coarse && countAt(o, heights, blocksX, blocksY, 2.0 * guess).patches < target)
        coarse = 2.0 * guess;
    for (int k = 0; k < 200 && coarse - fine > 1e-9 * coarse; ++k) {
        const double mid = 0.5 * (fine + coarse);
        (countAt(o, heights, blocksX, blocksY, mid).patches >= target ? fine : coarse) = mid;
    }
    const Trial a = countAt(o, heights, blocksX, blocksY, fine), b = countAt(o, heights, blocksX, blocksY, coarse);
    return a.patches - target <= target - b.patches ? Fit{fine, a, fewest.patches} : Fit{coarse, b, fewest.patches};
}

// One axis of the city's grid: the coordinates of its cut lines, and for each cell whether it lies in
// a block (under a building) and for each block the index of its first line.
struct Axis {
    std::vector<double> lines;
    std::vector<char> inBlock;
    std::vector<int> blockFirst;
};

Axis makeAxis(int blocks, int streetCuts, int blockCuts, double street, double block) {
    Axis a;
    const double period = street + block;
    auto segment = [&](double start, double length, int n, bool isBlock) {
        if (isBlock) a.blockFirst.push_back(static_cast<int>(a.lines.size()));
        for (int t = 0; t < n; ++t) {
            a.lines.push_back(t == 0 ? start : start + length * t / n);
            a.inBlock.push_back(isBlock ? 1 : 0);
        }
    };
    for (int q = 0; q < blocks; ++q) {
        segment(q * period, street, streetCuts, false);
        segment(q * period + street, block, blockCuts, true);
    }
    segment(blocks * period, street, streetCuts, false);
    a.lines.push_back(blocks * period + street);
    return a;
}

void addQuad(SceneBuilder& b, int v0, int v1, int v2, int v3, int surface) {
    b.addPatch({v0, v1, v2, v3}, surface);
}

}  // namespace

CityLayout cityLayout(const CityOptions& o, const std::string& source) {
    const int64_t target = o.facets;
    const int b0 =
        o.blocks > 0 ? o.blocks : std::max(1, static_cast<int>(std::floor(std::sqrt(double(target)) / 8.0 + 0.5)));
    const int reach = o.blocks > 0 ? 0 : static_cast<int>(0.3 * b0) + 1;
    // Heights of the largest city tried, so building k has the same height whatever the layout.
    std::vector<double> heights;
    const size_t most = static_cast<size_t>(b0 + reach) * static_cast<size_t>(b0 + reach + 1);
    uint64_t state = o.seed;
    for (size_t k = 0; k < most; ++k) {
        const double u = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;  // [0, 1)
        heights.push_back(o.height * (1.0 + o.spread * (2.0 * u - 1.0)));
    }

    struct Candidate {
        int bx, by;
    };
    std::vector<Candidate> order;
    if (o.blocks > 0) {
        order.push_back({b0, b0});
    } else {
        // b0 first, then ever farther from it, more blocks before fewer: b x b, then b x (b + 1).
        for (int d = 0; d <= reach; ++d)
            for (const int b : {b0 + d, b0 - d}) {
                if (b < 1 || (d == 0 && b < b0 + d)) continue;  // d = 0 lists b0 once
                order.push_back({b, b});
                order.push_back({b, b + 1});
            }
    }
    int bestX = 0, bestY = 0;
    Fit best{0.0, {0, 0, 0}, 0};
    int64_t bestMiss = -1;
    for (const Candidate& c : order) {
        const Fit fit = fitFacetSize(o, heights, c.bx, c.by, target);
        const int64_t miss = fit.trial.patches > target ? fit.trial.patches - target : target - fit.trial.patches;
        if (bestMiss < 0 || miss < bestMiss) {
            bestMiss = miss;
            best = fit;
            bestX = c.bx;
            bestY = c.by;
        }
        if (100 * miss <= target) break;  // within 1%
    }
    if (best.fewest > target) {  // only with a fixed block count: b0 ~ sqrt(facets) / 8 needs ~ facets / 8
        throw InputError(source, 0,
                         "bad value for 'facets': " + std::to_string(target) +
                             " is too few for blocks=" + std::to_string(o.blocks) + ", which needs at least " +
                             std::to_string(best.fewest) + " (one facet per face); raise facets or lower blocks");
    }

    CityLayout layout;
    layout.blocksX = bestX;
    layout.blocksY = bestY;
    layout.streetCuts = static_cast<int>(best.trial.streetCuts);
    layout.blockCuts = static_cast<int>(best.trial.blockCuts);
    const size_t buildings = static_cast<size_t>(bestX) * static_cast<size_t>(bestY);
    layout.heights.assign(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(buildings));
    for (const double h : layout.heights) layout.storeys.push_back(static_cast<int>(cuts(h, best.facet)));
    layout.sizeX = bestX * (o.street + o.block) + o.street;
    layout.sizeY = bestY * (o.street + o.block) + o.street;
    layout.patches = best.trial.patches;
    return layout;
}

void addCity(SceneBuilder& b, double scale, const CityOptions& o) {
    const CityLayout layout = cityLayout(o, b.source());
    const int ms = layout.streetCuts, mb = layout.blockCuts;
    const Axis ax = makeAxis(layout.blocksX, ms, mb, o.street, o.block);
    const Axis ay = makeAxis(layout.blocksY, ms, mb, o.street, o.block);
    const int nx = static_cast<int>(ax.lines.size()) - 1, ny = static_cast<int>(ay.lines.size()) - 1;

    const int ground = b.surface("ground"), roofs = b.surface("roofs");
    const int walls[4] = {b.surface("walls_south"), b.surface("walls_east"), b.surface("walls_north"),
                          b.surface("walls_west")};
    auto vertex = [&](double x, double y, double z) { return b.addVertex(scale * Vec3(x, y, z)); };

    // The ground: every cell not under a building. Its vertices are made as first used, so the grid
    // points inside a footprint are never made.
    std::vector<int> groundIds(static_cast<size_t>(nx + 1) * static_cast<size_t>(ny + 1), -1);
    auto groundVertex = [&](int i, int j) {
        int& id = groundIds[static_cast<size_t>(j) * static_cast<size_t>(nx + 1) + static_cast<size_t>(i)];
        if (id < 0) id = vertex(ax.lines[static_cast<size_t>(i)], ay.lines[static_cast<size_t>(j)], 0.0);
        return id;
    };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            if (ax.inBlock[static_cast<size_t>(i)] && ay.inBlock[static_cast<size_t>(j)]) continue;
            addQuad(b, groundVertex(i, j), groundVertex(i + 1, j), groundVertex(i + 1, j + 1), groundVertex(i, j + 1),
                    ground);
        }

    // The buildings. A footprint's boundary, walked counter-clockwise seen from above from its
    // south-west corner, is the ring of 4 mb grid points; wall facet s at storey k spans ring points s
    // and s + 1 between levels k and k + 1, and (ring tangent) x (up) points out of the building.
    std::vector<int> roof;
    for (int by = 0; by < layout.blocksY; ++by)
        for (int bx = 0; bx < layout.blocksX; ++bx) {
            const size_t k = static_cast<size_t>(by) * static_cast<size_t>(layout.blocksX) + static_cast<size_t>(bx);
            const double h = layout.heights[k];
            const int storeys = layout.storeys[k];
            const int i0 = ax.blockFirst[static_cast<size_t>(bx)], j0 = ay.blockFirst[static_cast<size_t>(by)];
            roof.assign(static_cast<size_t>((mb + 1) * (mb + 1)), 0);
            for (int v = 0; v <= mb; ++v)
                for (int u = 0; u <= mb; ++u)
                    roof[static_cast<size_t>(v * (mb + 1) + u)] =
                        vertex(ax.lines[static_cast<size_t>(i0 + u)], ay.lines[static_cast<size_t>(j0 + v)], h);
            auto roofId = [&](int u, int v) { return roof[static_cast<size_t>(v * (mb + 1) + u)]; };
            for (int v = 0; v < mb; ++v)
                for (int u = 0; u < mb; ++u)
                    addQuad(b, roofId(u, v), roofId(u + 1, v), roofId(u + 1, v + 1), roofId(u, v + 1), roofs);

            // Ring points as (u, v) offsets from the south-west corner.
            std::vector<std::pair<int, int>> points;
            for (int t = 0; t < mb; ++t) points.emplace_back(t, 0);        // south side, eastwards
            for (int t = 0; t < mb; ++t) points.emplace_back(mb, t);       // east side, northwards
            for (int t = 0; t < mb; ++t) points.emplace_back(mb - t, mb);  // north side, westwards
            for (int t = 0; t < mb; ++t) points.emplace_back(0, mb - t);   // west side, southwards
            const size_t n = points.size();
            // Level ids, storey by storey: level 0 is the ground's, the last the roof's edge.
            std::vector<std::vector<int>> levels(static_cast<size_t>(storeys) + 1, std::vector<int>(n));
            for (size_t s = 0; s < n; ++s) {
                const auto [u, v] = points[s];
                levels[0][s] = groundVertex(i0 + u, j0 + v);
                levels[static_cast<size_t>(storeys)][s] = roofId(u, v);
            }
            for (int z = 1; z < storeys; ++z)
                for (size_t s = 0; s < n; ++s) {
                    const auto [u, v] = points[s];
                    levels[static_cast<size_t>(z)][s] = vertex(ax.lines[static_cast<size_t>(i0 + u)],
                                                               ay.lines[static_cast<size_t>(j0 + v)], h * z / storeys);
                }
            for (int side = 0; side < 4; ++side)
                for (int z = 0; z < storeys; ++z)
                    for (int t = 0; t < mb; ++t) {
                        const size_t s = static_cast<size_t>(side * mb + t), s1 = (s + 1) % n;
                        const auto& lo = levels[static_cast<size_t>(z)];
                        const auto& hi = levels[static_cast<size_t>(z) + 1];
                        addQuad(b, lo[s], lo[s1], hi[s1], hi[s], walls[side]);
                    }
        }
}

int canyonCutsAcross(double across, const CanyonOptions& o) {
    const double q = std::floor(o.cuts * across / o.length + 0.5);
    return q < 1.0 ? 1 : q > kCanyonMaxAcross ? kCanyonMaxAcross : static_cast<int>(q);
}

void addCanyon(SceneBuilder& b, double scale, const CanyonOptions& o) {
    const int n = o.cuts, mw = canyonCutsAcross(o.width, o), mh = canyonCutsAcross(o.height, o);
    const double l = o.length, w = o.width, h = o.height;
    auto at = [](double extent, int t, int m) { return t == m ? extent : extent * t / m; };
    auto vertex = [&](double x, double y, double z) { return b.addVertex(scale * Vec3(x, y, z)); };

    const int floor = b.surface("floor"), wallY0 = b.surface("wall_y0"), wallY1 = b.surface("wall_y1");
    std::vector<int> floorIds;  // (mw + 1) rows of n + 1
    for (int v = 0; v <= mw; ++v)
        for (int t = 0; t <= n; ++t) floorIds.push_back(vertex(at(l, t, n), at(w, v, mw), 0.0));
    auto floorId = [&](int t, int v) { return floorIds[static_cast<size_t>(v * (n + 1) + t)]; };
    for (int v = 0; v < mw; ++v)
        for (int t = 0; t < n; ++t)
            addQuad(b, floorId(t, v), floorId(t + 1, v), floorId(t + 1, v + 1), floorId(t, v + 1), floor);

    // A wall's grid: level 0 is the floor's edge row.
    auto wall = [&](int floorRow, double y, bool facesPlusY, int surface) {
        std::vector<int> ids;  // (mh + 1) levels of n + 1
        for (int t = 0; t <= n; ++t) ids.push_back(floorId(t, floorRow));
        for (int z = 1; z <= mh; ++z)
            for (int t = 0; t <= n; ++t) ids.push_back(vertex(at(l, t, n), y, at(h, z, mh)));
        auto id = [&](int t, int z) { return ids[static_cast<size_t>(z * (n + 1) + t)]; };
        for (int z = 0; z < mh; ++z)
            for (int t = 0; t < n; ++t) {
                if (facesPlusY)  // up, then along x: z x x = +y
                    addQuad(b, id(t, z), id(t, z + 1), id(t + 1, z + 1), id(t + 1, z), surface);
                else  // along x, then up: x x z = -y
                    addQuad(b, id(t, z), id(t + 1, z), id(t + 1, z + 1), id(t, z + 1), surface);
            }
    };
    wall(0, 0.0, true, wallY0);
    wall(mw, w, false, wallY1);
}

}  // namespace ff
