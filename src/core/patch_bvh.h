// Axis-aligned boxes of the patches in a bounding-volume hierarchy (median split on the longest axis of
// the centroids, up to 4 patches a leaf), built once per scene: the culling structure of the visibility
// layer (which pairs some patch might block). Double precision, scene-relative coordinates.
#pragma once
#include <cstdint>
#include <vector>

#include "core/scene.h"

namespace ff {

struct Box {
    Vec3 lo{0.0}, hi{0.0};
    void extend(const Vec3& p);
    void extend(const Box& b);
    // True when the two boxes share interior points after shrinking `other` by `margin` on every side:
    // boxes that merely touch (a wall in the face of a room-sized box) do not overlap.
    bool overlapsInterior(const Box& other, double margin) const;
};

Box polygonBox(const Patch& patch);

class PatchBoxTree {
public:
    // subset: the patches the tree holds (all when null); patchBox() answers for every patch.
    explicit PatchBoxTree(const Scene& scene, const std::vector<uint32_t>* subset = nullptr);

    // Calls visit(patch index) for every patch whose box overlaps the interior of `query` shrunk by
    // `margin` (Box::overlapsInterior), until visit returns true; then returns true. Order: depth first.
    template <class Visit>
    bool anyOverlapping(const Box& query, double margin, Visit&& visit) const;

    // Calls visit(patch index) for the patches whose box is within `bound` of p, nearer boxes first
    // (depth first, the nearer child first); visit returns the bound from then on (the distance of the
    // best patch found so far, say), so that farther boxes are pruned. Returns the last bound.
    template <class Visit>
    double nearestFirst(const Vec3& p, double bound, Visit&& visit) const;

    const Box& patchBox(size_t patch) const { return boxes_[patch]; }

private:
    struct Node {
        Box box;
        uint32_t first = 0;  // leaf: first index into order_; inner: index of the right child
        uint32_t count = 0;  // leaf: number of patches; inner: 0 (left child is the next node)
    };
    uint32_t build(uint32_t begin, uint32_t end, const std::vector<Vec3>& centres);
    std::vector<Box> boxes_;
    std::vector<uint32_t> order_;
    std::vector<Node> nodes_;
};

template <class Visit>
bool PatchBoxTree::anyOverlapping(const Box& query, double margin, Visit&& visit) const {
    if (nodes_.empty()) return false;
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (!node.box.overlapsInterior(query, margin)) continue;
        if (node.count > 0) {
            for (uint32_t k = node.first; k < node.first + node.count; ++k) {
                const uint32_t p = order_[k];
                if (boxes_[p].overlapsInterior(query, margin) && visit(size_t(p))) return true;
            }
        } else {
            const uint32_t self = uint32_t(&node - nodes_.data());
            stack[top++] = node.first;
            stack[top++] = self + 1;
        }
    }
    return false;
}

// Distance from p to the box (0 inside).
inline double boxDistance(const Box& b, const Vec3& p) {
    const Vec3 d = glm::max(glm::max(b.lo - p, p - b.hi), Vec3{0.0});
    return length(d);
}

template <class Visit>
double PatchBoxTree::nearestFirst(const Vec3& p, double bound, Visit&& visit) const {
    if (nodes_.empty()) return bound;
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t index = stack[--top];
        const Node& node = nodes_[index];
        if (boxDistance(node.box, p) > bound) continue;
        if (node.count > 0) {
            for (uint32_t k = node.first; k < node.first + node.count; ++k) {
                const uint32_t q = order_[k];
                if (boxDistance(boxes_[q], p) <= bound) bound = visit(size_t(q));
            }
        } else {
            const uint32_t left = index + 1, right = node.first;
            // The nearer child is pushed last, so it is visited first.
            const bool leftNearer = boxDistance(nodes_[left].box, p) <= boxDistance(nodes_[right].box, p);
            stack[top++] = leftNearer ? right : left;
            stack[top++] = leftNearer ? left : right;
        }
    }
    return bound;
}

}  // namespace ff
