// Receiving points of the point-based methods (DESIGN.md: ReceiverRule), with the area weights that turn
// their differential rows F(dA_r -> A_j) into patch rows: F_ij = Σ_r w_ir F(dA_r -> A_j) / A_i.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/scene.h"

namespace ff {

struct ReceiverRule {
    enum Kind { Vertices, Centroid, Gauss } kind = Centroid;
    int order = 1;  // Gauss points per direction (gauss:K)
    std::string describe() const;  // "vertices", "centroid", "gauss:3"
};

// "vertices", "centroid" or "gauss:K" (1 <= K <= 16); throws InputError naming --receivers.
ReceiverRule parseReceiverRule(const std::string& text);

inline constexpr double kVertexNudge = 1e-3;

struct Receiver {
    Vec3 point;   // relative to the scene's origin
    Vec3 normal;  // unit
    std::vector<std::pair<int, double>> uses;  // (patch, area weight): the patches this point serves
};

// vertices: each patch's vertices with weight A_i/m (m vertices); a vertex shared by patches with the
// same normal is one receiver serving all of them, moved kVertexNudge of the way toward the mean
// centroid of those patches so that walls meeting at the vertex are not seen edge-on. centroid: one per patch, weight A_i. gauss:K: the
// K×K Gauss rule of core/quadrature.h over each patch (weights sum to A_i).
std::vector<Receiver> makeReceivers(const Scene& scene, const ReceiverRule& rule);

// A selection of receivers by index, e.g. "0,5,10-12" (single indices and inclusive ranges, comma-
// separated): sorted, without repeats. Throws InputError naming `option` for anything else.
std::vector<size_t> parseIndexList(const std::string& text, const std::string& option);

}  // namespace ff
