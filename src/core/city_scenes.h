// The urban built-in scenes' geometry (registered in core/builtin_scenes.cpp as builtin:city and
// builtin:canyon): a procedural city of box buildings on a ground of streets, and one street canyon.
// Both are quads only, counter-clockwise seen from their front, with the vertices that coincide shared
// by id. Coordinates use + - * / and sqrt only, in one fixed order, and core/city_scenes.cpp is compiled
// without fused multiply-adds, so a spec gives the same scene bit for bit on every machine.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

// builtin:city. x is east, y north, z up; lengths in the scene's own units (metres, say).
struct CityOptions {
    int facets = 1000;     // the patch count aimed at
    int blocks = 0;        // blocks along each side; 0: chosen from facets (cityLayout)
    uint64_t seed = 1;     // of the building heights' generator (splitmix64)
    double street = 12.0;  // width of every street canyon, and of the street around the city
    double block = 24.0;   // side of each block's square building
    double height = 20.0;  // mean building height
    double spread = 0.5;   // heights are uniform in [height (1 - spread), height (1 + spread)], 0 <= spread < 1
};

// How a city is cut into facets. Along x the ground is street, block, street, ..., block, street
// (blocksX blocks); along y likewise with blocksY. Each street is cut into streetCuts facets across,
// each block side into blockCuts, and building k's walls into storeys[k] facets up; the ground between
// the buildings, the roofs and the walls share those cuts, so every edge meets one other patch's edge.
struct CityLayout {
    int blocksX = 0, blocksY = 0;
    int streetCuts = 0, blockCuts = 0;
    std::vector<double> heights;      // per building, row by row (y outer, x inner)
    std::vector<int> storeys;         // wall facets up each building, in the same order
    double sizeX = 0.0, sizeY = 0.0;  // the ground rectangle [0, sizeX] x [0, sizeY]
    int64_t patches = 0;              // ground + roofs + walls
};

// The layout of `options`. Facets are near-squares of one size s: a length L gets max(1, round(L / s))
// facets. The patch count is cellsX cellsY + 4 blockCuts Σ storeys, where cellsX = (blocksX + 1)
// streetCuts + blocksX blockCuts (and cellsY likewise) counts the ground-and-roof cells along a side;
// s is found by bisection to bring it as close to `facets` as it can come. With blocks = 0 the city
// grows with `facets`: b0 = max(1, round(sqrt(facets) / 8)) (some 64 facets a block, ground
// included), and the candidates b x b then b x (b + 1) for b = b0, b0 + 1, b0 - 1, b0 + 2, ... up to
// |b - b0| = 0.3 b0 + 1 are tried in that order; the first whose count comes within 1% of `facets`
// is taken, else the closest. Over 19,200 layouts (street, block 1 to 100, height 1 to 100, spread
// 0 to 0.9) the count was within 5.4% of facets from 1000 up, 15% below. A fixed `blocks` keeps
// the city and varies only the facet size. Throws InputError(source, 0, ...) naming `facets` when a
// fixed `blocks` needs more facets than asked for (one per face at least).
CityLayout cityLayout(const CityOptions& options, const std::string& source);

// Adds the city to `builder`, every coordinate multiplied by `scale`: first the ground (surface ground,
// z = 0, facing up, the streets only: no facet under a building), its cells row by row (y outer);
// then building by building, row by row: the roof (surface roofs, facing up, row by row), then the
// walls facing south (-y), east, north and west (surfaces walls_south, walls_east, walls_north,
// walls_west), each row by row from the ground up. No bottom faces. Throws as cityLayout does.
void addCity(SceneBuilder& builder, double scale, const CityOptions& options);

// builtin:canyon: one street canyon along x, open at the top and at both ends.
struct CanyonOptions {
    double height = 1.0;  // of the walls
    double width = 1.0;   // of the floor, between the walls
    double length = 20.0;
    int cuts = 20;  // facets along the length
};

// Facets of the canyon across the floor and up each wall: max(1, round(cuts · width / length)) and
// max(1, round(cuts · height / length)), at most kCanyonMaxAcross, so facets are near-squares.
inline constexpr int kCanyonMaxAcross = 1000;
int canyonCutsAcross(double across, const CanyonOptions& options);

// Adds the canyon, coordinates multiplied by `scale`: the floor (surface floor) [0, length] x [0, width]
// at z = 0 facing up, then the walls wall_y0 (y = 0, facing +y) and wall_y1 (y = width, facing -y), of
// height `height`, each row by row (across or up outer, along x inner). The walls' lower edges share
// the floor's vertices.
void addCanyon(SceneBuilder& builder, double scale, const CanyonOptions& options);

}  // namespace ff
