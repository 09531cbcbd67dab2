#include "core/patch_bvh.h"

#include <algorithm>

#include "core/error.h"

namespace ff {

void Box::extend(const Vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

void Box::extend(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
}

bool Box::overlapsInterior(const Box& other, double margin) const {
    for (int a = 0; a < 3; ++a) {
        if (!(lo[a] < other.hi[a] - margin && hi[a] > other.lo[a] + margin)) return false;
    }
    return true;
}

Box polygonBox(const Patch& patch) {
    Box b{patch.vertices.front(), patch.vertices.front()};
    for (const Vec3& v : patch.vertices) b.extend(v);
    return b;
}

PatchBoxTree::PatchBoxTree(const Scene& scene, const std::vector<uint32_t>* subset) {
    const size_t n = scene.patches.size();
    FF_CHECK(n, <, size_t(UINT32_MAX));
    std::vector<Vec3> centres;
    boxes_.reserve(n);
    centres.reserve(n);
    for (const Patch& p : scene.patches) {
        boxes_.push_back(polygonBox(p));
        centres.push_back(0.5 * (boxes_.back().lo + boxes_.back().hi));
    }
    if (subset) {
        order_ = *subset;
    } else {
        order_.reserve(n);
        for (size_t k = 0; k < n; ++k) order_.push_back(uint32_t(k));
    }
    if (!order_.empty()) {
        nodes_.reserve(2 * order_.size());
        build(0, uint32_t(order_.size()), centres);
    }
}

// Depth is at most log2(n / 4) + 1 with median splits, far below the traversal stack of 64.
uint32_t PatchBoxTree::build(uint32_t begin, uint32_t end, const std::vector<Vec3>& centres) {
    const uint32_t index = uint32_t(nodes_.size());
    nodes_.push_back({});
    Box box = boxes_[order_[begin]];
    Box centreBox{centres[order_[begin]], centres[order_[begin]]};
    for (uint32_t k = begin; k < end; ++k) {
        box.extend(boxes_[order_[k]]);
        centreBox.extend(centres[order_[k]]);
    }
    nodes_[index].box = box;
    if (end - begin <= 4) {
        nodes_[index].first = begin;
        nodes_[index].count = end - begin;
        return index;
    }
    const Vec3 extent = centreBox.hi - centreBox.lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    const uint32_t mid = begin + (end - begin) / 2;
    // Ties broken by index, so the tree (and the culling's visiting order) is deterministic.
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](uint32_t a, uint32_t b) {
        return centres[a][axis] < centres[b][axis] || (centres[a][axis] == centres[b][axis] && a < b);
    });
    build(begin, mid, centres);
    const uint32_t right = build(mid, end, centres);
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
}

}  // namespace ff
