#include "core/closed_solids.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <tuple>

#include "core/polygon.h"

namespace ff {

namespace {

// Work caps: the winding numbers cost (patches outside a group) × (its faces) solid angles, the side
// table patches × groups bytes. Groups past them are left out (no skipping for them).
constexpr double kMaxWindingWork = 2e7;
constexpr double kMaxSideTable = 5e7;
constexpr size_t kMaxConvexFaces = 2000;  // the convexity test costs faces × vertices

int findRoot(std::vector<int>& parent, int x) {
    while (parent[size_t(x)] != x) {
        parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
        x = parent[size_t(x)];
    }
    return x;
}

}  // namespace

double signedSolidAngle(const Vec3& p, std::span<const Vec3> polygon) {
    double omega = 0.0;
    const Vec3 a = polygon[0] - p;
    const double la = length(a);
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
        const Vec3 b = polygon[k] - p, c = polygon[k + 1] - p;
        const double lb = length(b), lc = length(c);
        const double numerator = dot(a, cross(b, c));
        const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
        // Positive numerator: p sees the triangle's back (its normal (b - a) × (c - a) points away).
        omega -= 2.0 * std::atan2(numerator, denominator);
    }
    return omega;
}

void ClosedSolids::findConvexShells(const std::vector<Patch>& p,
                                    const std::map<std::pair<int, int>, std::vector<int>>& edges,
                                    std::vector<int>& parent) {
    const size_t n = p.size();
    shell_.assign(n, -1);
    silhouette_.assign(n, -1);
    std::vector<uint8_t> bad(n, 0);
    std::map<int, std::vector<std::pair<int, int>>> boundary;  // root -> edges used once
    for (const auto& [edge, users] : edges) {
        const auto reverse = edges.find({edge.second, edge.first});
        if (users.size() > 1 || (reverse != edges.end() && reverse->second.size() > 1)) {
            for (int u : users) bad[size_t(findRoot(parent, u))] = 1;
        } else if (reverse == edges.end()) {
            boundary[findRoot(parent, users[0])].push_back(edge);
        }
    }
    std::map<int, std::vector<size_t>> members;
    for (size_t i = 0; i < n; ++i) members[findRoot(parent, int(i))].push_back(i);
    for (const auto& [root, list] : members) {
        if (list.size() < 2 || list.size() > kMaxConvexFaces || bad[size_t(root)]) continue;
        double size = 0.0;
        for (size_t i : list) size = std::max(size, length(p[i].centroid - p[list[0]].centroid) + p[i].radius);
        const double tol = 1e-9 * size;
        bool convex = true;
        for (size_t f : list)
            for (size_t i : list)
                for (const Vec3& v : p[i].vertices) convex = convex && dot(p[f].normal, v - p[f].centroid) <= tol;
        if (!convex) continue;
        // The edges used once close the hull's missing faces: loops, each planar (a desk without its
        // bottom has one, a table leg's tube two).
        std::vector<Hole> holes;
        const auto hole = boundary.find(root);
        bool planar = true;
        if (hole != boundary.end()) {
            std::map<int, int> next;
            for (const auto& [a, b] : hole->second) planar = planar && next.emplace(a, b).second;
            std::map<int, bool> visited;
            for (const auto& [start, unused] : next) {
                if (!planar || visited[start]) continue;
                std::vector<Vec3> loop;
                for (int v = start; !visited[v];) {
                    visited[v] = true;
                    loop.push_back(position_[size_t(v)]);
                    const auto it = next.find(v);
                    if (it == next.end()) {
                        planar = false;
                        break;
                    }
                    v = it->second;
                }
                if (!planar) break;
                Vec3 normal{0.0};
                for (size_t k = 2; k < loop.size() && length(normal) <= tol * size; ++k)
                    normal = cross(loop[1] - loop[0], loop[k] - loop[0]);
                if (loop.size() < 3 || !(length(normal) > tol * size)) {
                    planar = false;
                    break;
                }
                normal /= length(normal);
                for (const Vec3& v : loop) planar = planar && std::abs(dot(normal, v - loop[0])) <= tol;
                // Oriented towards the shell: its faces' centroids lie on or in front of the hole's plane.
                double side = 0.0;
                for (size_t i : list) side += dot(normal, p[i].centroid - loop[0]);
                Vec3 lo = loop[0], hi = loop[0];
                for (const Vec3& v : loop) {
                    lo = glm::min(lo, v);
                    hi = glm::max(hi, v);
                }
                holes.push_back({side >= 0.0 ? normal : -normal, loop[0], lo, hi});
            }
        }
        if (!planar || holes.size() > kMaxHoles) continue;
        if (holes.size() > 1) coverHoles(p, list, holes, tol);
        for (size_t i : list) silhouette_[i] = static_cast<int>(holes_.size());
        holes_.push_back(holes);
        if (holes.size() > 1) continue;  // a tube: seen through, not a convex blocker
        for (size_t i : list) shell_[i] = static_cast<int>(shells_);
        ++shells_;
    }
}

void ClosedSolids::coverHoles(const std::vector<Patch>& patches, const std::vector<size_t>& group,
                              std::vector<Hole>& holes, double tol) const {
    for (Hole& hole : holes) {
        // The loop's box corners, projected onto the hole's plane, stand for the loop (it lies within).
        std::array<Vec3, 8> corners;
        for (int k = 0; k < 8; ++k) {
            const Vec3 v{(k & 1) ? hole.hi.x : hole.lo.x, (k & 2) ? hole.hi.y : hole.lo.y, (k & 4) ? hole.hi.z : hole.lo.z};
            corners[size_t(k)] = v - dot(hole.normal, v - hole.point) * hole.normal;
        }
        for (size_t i = 0; i < patches.size() && hole.cover < 0; ++i) {
            const Patch& c = patches[i];
            if (std::find(group.begin(), group.end(), i) != group.end()) continue;
            if (std::abs(dot(hole.normal, c.centroid - hole.point)) > tol + c.radius) continue;
            bool fits = std::abs(std::abs(dot(hole.normal, c.normal)) - 1.0) <= 1e-12 &&
                        isConvexPolygon(c.vertices, c.normal, 1e-12 * c.radius * c.radius);
            for (const Vec3& v : c.vertices) fits = fits && std::abs(dot(hole.normal, v - hole.point)) <= tol;
            const size_t m = c.vertices.size();
            for (size_t e = 0; e < m && fits; ++e) {
                const Vec3 edge = c.vertices[(e + 1) % m] - c.vertices[e];
                for (const Vec3& v : corners)
                    fits = fits && dot(cross(edge, v - c.vertices[e]), c.normal) >= -tol * length(edge);
            }
            if (fits) hole.cover = int(i);
        }
    }
}

ClosedSolids::ClosedSolids(const Scene& scene) {
    const auto& p = scene.patches;
    const size_t n = p.size();
    component_.assign(n, -1);
    // Vertices by exact position.
    std::map<std::tuple<double, double, double>, int> ids;
    auto idOf = [&](const Vec3& v) {
        const auto [it, added] = ids.try_emplace({v.x, v.y, v.z}, static_cast<int>(ids.size()));
        if (added) position_.push_back(v);
        return it->second;
    };
    // Directed edges: (from, to) -> patches using it that way.
    std::map<std::pair<int, int>, std::vector<int>> edges;
    for (size_t i = 0; i < n; ++i) {
        const auto& v = p[i].vertices;
        for (size_t k = 0; k < v.size(); ++k)
            edges[{idOf(v[k]), idOf(v[(k + 1) % v.size()])}].push_back(static_cast<int>(i));
    }
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    std::vector<uint8_t> open(n, 0);
    for (const auto& [edge, users] : edges) {
        const auto reverse = edges.find({edge.second, edge.first});
        const bool paired = users.size() == 1 && reverse != edges.end() && reverse->second.size() == 1;
        if (!paired) {
            for (int u : users) open[size_t(u)] = 1;
            continue;
        }
        const int a = findRoot(parent, users[0]), b = findRoot(parent, reverse->second[0]);
        if (a != b) parent[size_t(a)] = b;
    }
    findConvexShells(p, edges, parent);
    // Groups without an open patch.
    std::vector<uint8_t> groupOpen(n, 0);
    for (size_t i = 0; i < n; ++i)
        if (open[i]) groupOpen[size_t(findRoot(parent, int(i)))] = 1;
    std::map<int, std::vector<size_t>> members;
    for (size_t i = 0; i < n; ++i) {
        const int r = findRoot(parent, int(i));
        if (!groupOpen[size_t(r)]) members[r].push_back(i);
    }
    std::vector<std::vector<size_t>> groups;
    for (auto& [root, list] : members) {
        if (list.size() < 2) continue;
        if (double(n - list.size()) * double(list.size()) > kMaxWindingWork) continue;
        if (double(n) * double(groups.size() + 1) > kMaxSideTable) break;
        groups.push_back(std::move(list));
    }
    count_ = groups.size();
    positive_.assign(n * count_, 0);
    std::vector<size_t> inward;
    for (size_t c = 0; c < count_; ++c) {
        const auto& list = groups[c];
        for (size_t i : list) component_[i] = static_cast<int>(c);
        // Orientation from the enclosed volume (divergence theorem): positive for outward normals.
        double volume = 0.0;
        double size = 0.0;
        for (size_t i : list) {
            volume += p[i].area * dot(p[i].normal, p[i].centroid) / 3.0;
            size = std::max(size, length(p[i].centroid - p[list[0]].centroid) + p[i].radius);
        }
        const bool outward = volume > 0.0;
        if (!outward) inward.push_back(c);

        for (size_t i = 0; i < n; ++i) {
            if (component_[i] == static_cast<int>(c)) {
                positive_[i * count_ + c] = 1;  // on the surface, facing R+ (the group is oriented)
                continue;
            }
            double omega = 0.0;
            for (size_t f : list) omega += signedSolidAngle(p[i].centroid, p[f].vertices);
            const double w = omega / (4.0 * std::numbers::pi);
            const double rounded = std::round(w);
            if (std::abs(w - rounded) > 0.1) continue;  // on the surface or not a simple solid: unknown
            // R+: outside an outward solid (w = 0), inside an inward one (w = 1).
            positive_[i * count_ + c] = (outward && rounded == 0.0) || (!outward && rounded == 1.0) ? 1 : 0;
        }
    }
    // Enclosed: every patch in a closed group and in the R+ of one inward group (a closed room).
    bool allClosed = true;
    for (size_t i = 0; i < n; ++i) allClosed = allClosed && component_[i] >= 0;
    for (size_t c : inward) {
        bool all = allClosed;
        for (size_t i = 0; i < n && all; ++i) all = positive_[i * count_ + c] != 0;
        enclosed_ = enclosed_ || all;
    }
}

}  // namespace ff
