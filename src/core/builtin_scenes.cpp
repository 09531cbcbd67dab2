#include "core/builtin_scenes.h"

#include <array>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>

#include "core/city_scenes.h"
#include "core/error.h"
#include "core/polygon.h"

namespace ff {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One key of a spec. Reals are finite; the range is [lo, hi] with either end open.
struct ParamSpec {
    std::string name;
    std::optional<double> defaultValue;  // none: the scene derives it (b defaults to a)
    std::string defaultText;
    std::string meaning;
    bool integer = false;
    double lo = -kInf, hi = kInf;
    bool loOpen = false, hiOpen = false;

    bool inRange(double v) const { return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi); }
    std::string rangeText() const {
        std::ostringstream s;
        if (integer) {
            s << "an integer from " << static_cast<long long>(lo) << " to " << static_cast<long long>(hi);
        } else if (lo > -kInf && hi < kInf) {
            s << (loOpen ? "> " : ">= ") << lo << " and " << (hiOpen ? "< " : "<= ") << hi;
        } else if (lo > -kInf) {
            s << (loOpen ? "> " : ">= ") << lo;
        } else if (hi < kInf) {
            s << (hiOpen ? "< " : "<= ") << hi;
        } else {
            s << "any finite number";
        }
        return s.str();
    }
};

ParamSpec integerParam(std::string name, int def, int lo, int hi, std::string meaning) {
    ParamSpec p{std::move(name), def, std::to_string(def), std::move(meaning)};
    p.integer = true;
    p.lo = lo;
    p.hi = hi;
    return p;
}
ParamSpec positiveParam(std::string name, double def, std::string meaning) {
    std::ostringstream s;
    s << def;
    ParamSpec p{std::move(name), def, s.str(), std::move(meaning)};
    p.lo = 0.0;
    p.loOpen = true;
    return p;
}

class Params {
public:
    bool has(const std::string& name) const { return values_.count(name) != 0; }
    double real(const std::string& name) const { return values_.at(name); }
    int integer(const std::string& name) const { return static_cast<int>(values_.at(name)); }
    void set(const std::string& name, double v) { values_[name] = v; }

private:
    std::map<std::string, double> values_;
};

// Adds polygons given in the scene's own coordinates: scales them and shares vertices that coincide
// exactly (grid points are computed the same way on every face, so shared edges share vertices).
class Geometry {
public:
    Geometry(SceneBuilder& builder, double scale) : builder_(builder), scale_(scale) {}

    int surface(const std::string& name) { return builder_.surface(name); }
    // For scenes that share their vertices themselves (core/city_scenes.h).
    SceneBuilder& builder() { return builder_; }
    double scale() const { return scale_; }

    int vertex(const Vec3& p) {
        const std::array<double, 3> key{p.x, p.y, p.z};
        const auto found = ids_.find(key);
        if (found != ids_.end()) return found->second;
        const int id = builder_.addVertex(scale_ * p);
        ids_.emplace(key, id);
        return id;
    }

    void polygon(const std::vector<Vec3>& points, int surface) {
        std::vector<int> ids;
        ids.reserve(points.size());
        for (const Vec3& p : points) ids.push_back(vertex(p));
        builder_.addPatch(ids, surface, 0);
    }

    // The parallelogram corner + [0,1]·u + [0,1]·v as nu×nv quads, front normal along u×v; patches
    // row by row (v outer, u inner).
    void grid(const Vec3& corner, const Vec3& u, const Vec3& v, int nu, int nv, int surface) {
        auto at = [&](int i, int j) {
            return corner + (static_cast<double>(i) / nu) * u + (static_cast<double>(j) / nv) * v;
        };
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i)
                polygon({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}, surface);
    }

private:
    SceneBuilder& builder_;
    double scale_;
    std::map<std::array<double, 3>, int> ids_;
};

// cos and sin of k/n of a full turn, exact at quarter turns (so a square or an octagon has exact
// vertices on the axes).
std::pair<double, double> cosSinOfTurn(int k, int n) {
    if ((4 * k) % n == 0) {
        constexpr std::array<std::pair<double, double>, 4> quarter{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
        return quarter[static_cast<size_t>((4 * k / n) % 4)];
    }
    const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    return {std::cos(a), std::sin(a)};
}

std::vector<Vec3> regularPolygon(int n, double radius, double z) {
    std::vector<Vec3> points;
    for (int k = 0; k < n; ++k) {
        const auto [c, s] = cosSinOfTurn(k, n);
        points.push_back({radius * c, radius * s, z});
    }
    return points;
}

// The same points walked the other way round, still starting at vertex 0.
std::vector<Vec3> reversed(const std::vector<Vec3>& points) {
    std::vector<Vec3> r{points.front()};
    r.insert(r.end(), points.rbegin(), points.rend() - 1);
    return r;
}

const Vec3 kX{1, 0, 0}, kY{0, 1, 0}, kZ{0, 0, 1}, kO{0, 0, 0};

// Faces of an axis-aligned box, by the side they lie on: x0 is the face x = lo.x.
enum BoxFace : unsigned {
    kBoxX0 = 1u << 0,
    kBoxX1 = 1u << 1,
    kBoxY0 = 1u << 2,
    kBoxY1 = 1u << 3,
    kBoxZ0 = 1u << 4,
    kBoxZ1 = 1u << 5,
    kAllBoxFaces = (1u << 6) - 1,
};

// The faces of the box [lo, hi] named in `faces`, one patch each, outward normals, in the order x0, x1,
// y0, y1, z0, z1. Faces left out are those that rest on a floor or against a wall (they would coincide
// with the room's own patches). Corners take lo's or hi's coordinates as given, never lo + (hi - lo),
// so a face at x = hi.x lies exactly in that plane.
void cuboid(Geometry& g, const Vec3& lo, const Vec3& hi, unsigned faces, int surface) {
    auto c = [&](int ix, int iy, int iz) {
        return Vec3(ix ? hi.x : lo.x, iy ? hi.y : lo.y, iz ? hi.z : lo.z);
    };
    if (faces & kBoxX0) g.polygon({c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0)}, surface);  // z × y = -x
    if (faces & kBoxX1) g.polygon({c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1)}, surface);  // y × z = +x
    if (faces & kBoxY0) g.polygon({c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1)}, surface);  // x × z = -y
    if (faces & kBoxY1) g.polygon({c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0)}, surface);  // z × x = +y
    if (faces & kBoxZ0) g.polygon({c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0)}, surface);  // y × x = -z
    if (faces & kBoxZ1) g.polygon({c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)}, surface);  // x × y = +z
}

// The six faces of the closed room [0,lx]x[0,ly]x[0,lz], each n x n patches, normals inward, in the
// order x0, x1, y0, y1, z0, z1 under the given surface names.
void room(Geometry& g, double lx, double ly, double lz, int n, const std::array<const char*, 6>& names) {
    const Vec3 x{lx, 0, 0}, y{0, ly, 0}, z{0, 0, lz};
    g.grid(kO, y, z, n, n, g.surface(names[0]));  // x = 0, normal +x
    g.grid(x, z, y, n, n, g.surface(names[1]));   // x = lx, normal -x
    g.grid(kO, z, x, n, n, g.surface(names[2]));  // y = 0, normal +y
    g.grid(y, x, z, n, n, g.surface(names[3]));   // y = ly, normal -y
    g.grid(kO, x, y, n, n, g.surface(names[4]));  // z = 0, normal +z
    g.grid(z, y, x, n, n, g.surface(names[5]));   // z = lz, normal -z
}

void buildCube(const Params& p, Geometry& g) {
    room(g, 1.0, 1.0, 1.0, p.integer("n"), {"x0", "x1", "y0", "y1", "z0", "z1"});
    const double side = p.real("box");
    if (side > 0.0) {
        const double lo = 0.5 - 0.5 * side, hi = 0.5 + 0.5 * side;
        cuboid(g, {lo, lo, lo}, {hi, hi, hi}, kAllBoxFaces, g.surface("box"));
    }
}

// A piece of furniture of builtin:furnished-room: the box [lo, hi] in metres and the faces it shows.
struct Furniture {
    const char* name;
    Vec3 lo, hi;
    unsigned faces;
};

// Every piece but the shelf stands on the floor (no bottom face); the cabinet, bed, sofa and shelf
// stand against a wall (no face there). Pieces are at least 0.2 m apart.
const std::array<Furniture, 5> kFurniture{{
    {"table", {1.2, 1.3, 0.0}, {2.6, 2.1, 0.75}, kAllBoxFaces & ~kBoxZ0},
    {"cabinet", {0.0, 1.0, 0.0}, {0.6, 2.2, 2.0}, kAllBoxFaces & ~(kBoxZ0 | kBoxX0)},
    {"bed", {2.8, 2.4, 0.0}, {4.8, 4.0, 0.5}, kAllBoxFaces & ~(kBoxZ0 | kBoxY1)},
    {"sofa", {1.0, 0.0, 0.0}, {3.0, 0.9, 0.8}, kAllBoxFaces & ~(kBoxZ0 | kBoxY0)},
    {"shelf", {4.7, 0.5, 1.4}, {5.0, 2.0, 1.7}, kAllBoxFaces & ~kBoxX1},
}};

void buildFurnishedRoom(const Params& p, Geometry& g) {
    room(g, 5.0, 4.0, 3.0, p.integer("n"), {"wall_x0", "wall_x1", "wall_y0", "wall_y1", "floor", "ceiling"});
    for (const Furniture& f : kFurniture) cuboid(g, f.lo, f.hi, f.faces, g.surface(f.name));
}

// A box standing on z = 0: square footprint of side `side` centred at (cx, cy), turned by `degrees`
// about +z, height `height`. Top then the four sides, outward normals, no bottom.
void box(Geometry& g, double cx, double cy, double side, double height, double degrees, int surface) {
    const double a = degrees * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
    std::array<Vec3, 4> corner;
    const double h = 0.5 * side;
    const std::array<std::pair<double, double>, 4> local{{{-h, -h}, {h, -h}, {h, h}, {-h, h}}};  // CCW
    for (size_t k = 0; k < 4; ++k) {
        const auto [x, y] = local[k];
        corner[k] = {cx + c * x - s * y, cy + s * x + c * y, 0.0};
    }
    const Vec3 up{0, 0, height};
    g.polygon({corner[0] + up, corner[1] + up, corner[2] + up, corner[3] + up}, surface);
    for (size_t k = 0; k < 4; ++k) {
        const Vec3 a0 = corner[k], a1 = corner[(k + 1) % 4];
        g.polygon({a0, a1, a1 + up, a0 + up}, surface);  // tangent × up points outward
    }
}

void buildCornell(const Params& p, Geometry& g) {
    const int n = p.integer("n");
    g.grid(kO, kX, kY, n, n, g.surface("floor"));    // z = 0, normal +z
    g.grid(kZ, kY, kX, n, n, g.surface("ceiling"));  // z = 1, normal -z
    g.grid(kY, kX, kZ, n, n, g.surface("back"));     // y = 1, normal -y
    g.grid(kO, kY, kZ, n, n, g.surface("left"));     // x = 0, normal +x
    g.grid(kX, kZ, kY, n, n, g.surface("right"));    // x = 1, normal -x
    if (p.integer("blocks") == 1) {
        // The classic box's blocks (165 and 330 mm tall in a 555 mm room), rounded to the unit room.
        box(g, 0.65, 0.30, 0.30, 0.30, -17.0, g.surface("short_block"));
        box(g, 0.33, 0.65, 0.30, 0.60, 17.0, g.surface("tall_block"));
    }
}

void buildParallelSquares(const Params& p, Geometry& g) {
    const double a = p.real("a"), b = p.has("b") ? p.real("b") : a, d = p.real("d");
    g.polygon({{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}}, g.surface("bottom"));
    g.polygon({{0, 0, d}, {0, b, d}, {a, b, d}, {a, 0, d}}, g.surface("top"));
}

void buildPerpendicularSquares(const Params& p, Geometry& g) {
    const double w = p.real("w"), h = p.real("h"), l = p.real("l"), gap = p.real("gap");
    g.polygon({{0, 0, 0}, {l, 0, 0}, {l, w, 0}, {0, w, 0}}, g.surface("floor"));
    g.polygon({{0, 0, gap}, {0, 0, gap + h}, {l, 0, gap + h}, {l, 0, gap}}, g.surface("wall"));
}

void buildCoaxialDisks(const Params& p, Geometry& g) {
    const int n = p.integer("n");
    g.polygon(regularPolygon(n, p.real("r1"), 0.0), g.surface("bottom"));
    g.polygon(reversed(regularPolygon(n, p.real("r2"), p.real("h"))), g.surface("top"));
}

void buildTetrahedron(const Params&, Geometry& g) {
    const std::array<Vec3, 4> v{{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}};
    for (size_t k = 0; k < 4; ++k) {
        std::vector<Vec3> face;
        for (size_t m = 0; m < 4; ++m)
            if (m != k) face.push_back(v[m]);
        // Inward: towards the centre, the origin.
        if (dot(areaVector(face), face[0]) > 0.0) std::swap(face[1], face[2]);
        g.polygon(face, g.surface("face" + std::to_string(k)));
    }
}

void buildPrism(const Params& p, Geometry& g) {
    const int n = p.integer("n");
    const double h = p.real("h");
    const std::vector<Vec3> bottom = regularPolygon(n, 1.0, 0.0), top = regularPolygon(n, 1.0, h);
    g.polygon(bottom, g.surface("bottom"));
    g.polygon(reversed(top), g.surface("top"));
    const int side = g.surface("side");
    for (size_t k = 0; k < bottom.size(); ++k) {
        const size_t next = (k + 1) % bottom.size();
        g.polygon({bottom[k], top[k], top[next], bottom[next]}, side);  // up × tangent points inward
    }
}

void buildHinge(const Params& p, Geometry& g) {
    const double degrees = p.real("angle"), a = p.real("a"), b = p.real("b"), l = p.real("l");
    // Exact at a right angle, so the 90° hinge is the perpendicular-squares geometry bit for bit.
    const double rad = degrees * std::numbers::pi / 180.0;
    const double c = degrees == 90.0 ? 0.0 : std::cos(rad), s = degrees == 90.0 ? 1.0 : std::sin(rad);
    const Vec3 d{0, c, s};  // direction of the second rectangle away from the hinge
    g.polygon({{0, 0, 0}, {l, 0, 0}, {l, a, 0}, {0, a, 0}}, g.surface("base"));
    g.polygon({kO, b * d, b * d + l * kX, l * kX}, g.surface("flap"));  // normal d × x = (0, s, -c)
}

// The occluded oracle (tests/rays/mc_scenes.h): the blocker's shadow on the target's plane, seen from a
// floor point x, is the square of centre x (1 - 2/z) and half-width 2h/z; while it lies inside the
// target for every floor point, F(floor -> target) = F_unoccluded(floor -> target) - F(floor -> blocker)
// exactly, so the whole matrix has a closed-form reference (the study's occluded reference is tested
// against it).
void buildBlocker(const Params& p, Geometry& g) {
    const double f = p.real("f"), h = p.real("h"), z = p.real("z");
    const auto quadDown = [&](double half, double height, const char* name) {
        g.polygon({{-half, -half, height}, {-half, half, height}, {half, half, height}, {half, -half, height}},
                  g.surface(name));
    };
    quadDown(1.0, 2.0, "target");
    quadDown(h, z, "blocker");
    g.polygon({{-f, -f, 0}, {f, -f, 0}, {f, f, 0}, {-f, f, 0}}, g.surface("floor"));
}

void buildCity(const Params& p, Geometry& g) {
    CityOptions o;
    o.facets = p.integer("facets");
    o.blocks = p.integer("blocks");
    o.seed = static_cast<uint64_t>(p.integer("seed"));
    o.street = p.real("street");
    o.block = p.real("block");
    o.height = p.real("height");
    o.spread = p.real("spread");
    addCity(g.builder(), g.scale(), o);
}

void buildCanyon(const Params& p, Geometry& g) {
    addCanyon(g.builder(), g.scale(), {p.real("h"), p.real("w"), p.real("l"), p.integer("n")});
}

struct SceneDef {
    std::string name;
    std::string description;
    std::vector<ParamSpec> params;  // the scene's own; the common ones are appended
    std::function<void(const Params&, Geometry&)> build;
};

std::vector<ParamSpec> commonParams() {
    std::vector<ParamSpec> common;
    for (const char* axis : {"tx", "ty", "tz"}) {
        ParamSpec t{axis, 0.0, "0",
                    std::string("translation along ") + axis[1] +
                        "; it becomes the scene's origin, so relative coordinates stay exact"};
        common.push_back(t);
    }
    common.push_back(positiveParam("scale", 1.0, "uniform scale applied before the translation"));
    return common;
}

const std::vector<SceneDef>& sceneDefs() {
    static const std::vector<SceneDef> defs = [] {
        std::vector<SceneDef> d;
        ParamSpec boxSide{"box", 0.0, "0",
                          "side of a centred axis-aligned box inside the cube, an obstruction (0: none)"};
        boxSide.lo = 0.0;
        boxSide.hi = 1.0;
        boxSide.hiOpen = true;
        d.push_back({"cube",
                     "Closed unit cube [0,1]^3, all normals inward, each face split into n x n squares. "
                     "Patches face by face in the order x0, x1, y0, y1, z0, z1 (surfaces named by face: "
                     "x0 is the face x = 0), row by row within a face. box=S > 0 appends the 6 faces of "
                     "the box [0.5-S/2, 0.5+S/2]^3 (surface box), one patch each, outward normals, in "
                     "the same face order: it hides parts of the cube from one another.",
                     {integerParam("n", 1, 1, 200, "squares along each edge of a face"), boxSide},
                     buildCube});
        d.push_back({"cornell",
                     "Cornell-box-like room [0,1]^3, z up, open on the side y = 0 (where the camera "
                     "stands): floor (z=0), ceiling (z=1), back (y=1), left (x=0), right (x=1) walls, in "
                     "that order and so named as surfaces, each split into n x n squares, normals "
                     "inward. blocks=1 adds short_block (0.3 x 0.3 x 0.3 at (0.65,0.30), turned -17 "
                     "degrees) and tall_block (0.3 x 0.3 x 0.6 at (0.33,0.65), turned +17 degrees): "
                     "top then 4 sides each, no bottom, outward normals, standing on the floor and "
                     "clear of the walls.",
                     {integerParam("n", 4, 1, 200, "squares along each edge of a wall"),
                      integerParam("blocks", 0, 0, 1, "1 adds the short and the tall block")},
                     buildCornell});
        {
            ParamSpec b{"b", std::nullopt, "a", "side along y"};
            b.lo = 0.0;
            b.loOpen = true;
            d.push_back({"parallel-squares",
                         "Two directly opposed a x b rectangles at distance d: patch 0 (surface bottom) "
                         "in z=0 spanning [0,a]x[0,b] with normal +z, patch 1 (surface top) in z=d, same "
                         "extent, normal -z.",
                         {positiveParam("a", 1.0, "side along x"), b,
                          positiveParam("d", 1.0, "distance between the planes")},
                         buildParallelSquares});
        }
        {
            ParamSpec gap{"gap", 0.0, "0",
                          "height of the wall's lower edge above the floor (0: common edge)"};
            gap.lo = 0.0;
            d.push_back({"perpendicular-squares",
                         "A floor and a wall at a right angle: patch 0 (surface floor) in z=0, x in "
                         "[0,l], y in [0,w], normal +z; patch 1 (surface wall) in y=0, x in [0,l], z in "
                         "[gap, gap+h], normal +y. gap=0 gives a common edge.",
                         {positiveParam("w", 1.0, "floor depth along y"),
                          positiveParam("h", 1.0, "wall height along z"),
                          positiveParam("l", 1.0, "common length along x"), gap},
                         buildPerpendicularSquares});
        }
        d.push_back({"coaxial-disks",
                     "Two coaxial disks approximated by regular n-gons: patch 0 (surface bottom) of "
                     "circumradius r1 in z=0 with normal +z, patch 1 (surface top) of circumradius r2 in "
                     "z=h with normal -z; vertices at angles 2*pi*k/n (the top one walked clockwise seen "
                     "from +z, starting at angle 0).",
                     {positiveParam("r1", 1.0, "circumradius of the lower n-gon"),
                      positiveParam("r2", 1.0, "circumradius of the upper n-gon"),
                      positiveParam("h", 1.0, "distance between the disks"),
                      integerParam("n", 64, 3, 1024, "vertices of each n-gon")},
                     buildCoaxialDisks});
        d.push_back({"tetrahedron",
                     "Closed regular tetrahedron with vertices (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1) "
                     "(edge 2*sqrt(2), centred at 0), normals inward; patch k (surface face<k>) is the "
                     "face opposite vertex k. For closure tests: each row sums to 1.",
                     {},
                     buildTetrahedron});
        d.push_back(
            {"prism",
             "Closed right prism over the regular n-gon of circumradius 1 (vertex k at angle "
             "2*pi*k/n), from z=0 to z=h, normals inward: patch 0 the bottom cap, patch 1 the "
             "top cap, then the n side rectangles (surface side), side k between vertices k "
             "and k+1. For closure tests.",
             {integerParam("n", 6, 3, 1024, "sides of the base polygon"), positiveParam("h", 1.0, "height")},
             buildPrism});
        {
            ParamSpec angle{"angle", 90.0, "90", "included angle between the rectangles, in degrees"};
            angle.lo = 0.0;
            angle.hi = 180.0;
            angle.loOpen = angle.hiOpen = true;
            d.push_back({"hinge",
                         "Two rectangles sharing an edge of length l on the x axis, both facing into "
                         "the wedge between them: patch 0 (surface base) in z=0, x in [0,l], y in [0,a], "
                         "normal +z; patch 1 (surface flap) spans x in [0,l] and b along "
                         "(0, cos(angle), sin(angle)), normal (0, sin(angle), -cos(angle)). angle=90 is "
                         "perpendicular-squares.",
                         {angle, positiveParam("a", 1.0, "width of patch 0 away from the edge"),
                          positiveParam("b", 1.0, "width of patch 1 away from the edge"),
                          positiveParam("l", 1.0, "length of the common edge")},
                         buildHinge});
        }
        d.push_back({"furnished-room",
                     "Closed room [0,5]x[0,4]x[0,3] (metres, z up), normals inward: walls wall_x0 (x=0), "
                     "wall_x1 (x=5), wall_y0 (y=0), wall_y1 (y=4), then floor (z=0) and ceiling (z=3), "
                     "each split into n x n rectangles, in that order. Then five pieces of furniture, "
                     "boxes with one patch per face, outward normals, faces in the order x0, x1, y0, y1, "
                     "z0, z1, each piece its own surface: table [1.2,2.6]x[1.3,2.1]x[0,0.75] on the floor "
                     "(5 faces); cabinet [0,0.6]x[1,2.2]x[0,2] on the floor against wall_x0 (4); bed "
                     "[2.8,4.8]x[2.4,4]x[0,0.5] on the floor against wall_y1 (4); sofa [1,3]x[0,0.9]x[0,0.8] "
                     "on the floor against wall_y0 (4); shelf [4.7,5]x[0.5,2]x[1.4,1.7] on wall_x1 (5). "
                     "Faces resting on the floor or a wall are left out; the room's patches under them "
                     "are not cut, so their covered parts see nothing. 6n^2 + 22 patches.",
                     {integerParam("n", 4, 1, 200, "rectangles along each edge of a wall, the floor, the ceiling")},
                     buildFurnishedRoom});
        {
            ParamSpec z{"z", 1.0, "1", "height of the blocker (between the floor and the target at z=2)"};
            z.lo = 0.0;
            z.hi = 2.0;
            z.loOpen = z.hiOpen = true;
            d.push_back({"blocker",
                         "A blocker between a floor and a target: patch 0 (surface target) [-1,1]^2 at z=2 "
                         "facing down, patch 1 (surface blocker) [-h,h]^2 at height z facing down, patch 2 "
                         "(surface floor) [-f,f]^2 at z=0 facing up. While f*|1-2/z| + 2h/z <= 1 the "
                         "blocker's shadow from every floor point lies inside the target, so F(floor -> "
                         "target) = F(floor -> target, unoccluded) - F(floor -> blocker) exactly.",
                         {positiveParam("f", 0.5, "half-width of the floor"),
                          positiveParam("h", 0.25, "half-width of the blocker"), z},
                         buildBlocker});
        }
        {
            ParamSpec spread{"spread", 0.5, "0.5",
                             "heights are uniform in [height (1 - spread), height (1 + spread)]"};
            spread.lo = 0.0;
            spread.hi = 1.0;
            spread.hiOpen = true;
            d.push_back(
                {"city",
                 "A procedural city, x east, y north, z up: the ground [0,X]x[0,Y] at z=0 facing up, a grid of "
                 "blocks with street canyons of width street between them (and a street of that width around "
                 "the city), on each block a box building of footprint block x block whose height is drawn, "
                 "building by building, from splitmix64 seeded by seed, uniform in [height (1-spread), height "
                 "(1+spread)]. Walls face out, flat roofs face up, no bottom faces, no ground under a building. "
                 "Every face is cut into near-square quads of one size s (a length L gets max(1, round(L/s))), "
                 "s chosen so that the patch count comes as close to facets as it can (within a few percent "
                 "from 1000 facets up). blocks=0 makes the city grow with facets: b0 = round(sqrt(facets)/8) "
                 "blocks a side (some 64 facets a block), or the nearest b within 30% of b0 (b x b, then b x "
                 "(b+1) blocks) whose count comes within 1% of facets; blocks=B keeps a B x B city and only "
                 "refines it. Ground, roofs and walls share cut lines and vertices: every wall edge meets the ground, "
                 "the roof or the next wall facet. Patches: the ground row by row (surface ground), then "
                 "building by building, row by row, its roof (surface roofs) and its walls facing south, east, "
                 "north and west (walls_south, walls_east, walls_north, walls_west), each row by row from the "
                 "ground up. The same spec gives the same scene bit for bit on every machine.",
                 {integerParam("facets", 1000, 100, 2000000, "patch count aimed at (ground, roofs and walls)"),
                  integerParam("blocks", 0, 0, 1000, "blocks along each side; 0: chosen from facets"),
                  integerParam("seed", 1, 0, 2147483647, "seed of the building heights (splitmix64)"),
                  positiveParam("street", 12.0, "width of the street canyons and of the street around the city"),
                  positiveParam("block", 24.0, "side of each building's square footprint"),
                  positiveParam("height", 20.0, "mean building height"), spread},
                 buildCity});
        }
        d.push_back({"canyon",
                     "One street canyon along x, open at the top and at both ends: patches of the floor "
                     "(surface floor) [0,l]x[0,w] at z=0 facing up, then of the walls wall_y0 (y=0, facing +y) "
                     "and wall_y1 (y=w, facing -y), of height h, facing each other; n facets along the length, "
                     "max(1, round(n w/l)) across the floor and max(1, round(n h/l)) up each wall (at most "
                     "1000), row by row with x inner; the walls' lower edges share the floor's vertices. The "
                     "floor's view factor to the sky, 1 - (its factors to the walls), exceeds the infinitely "
                     "long canyon's sqrt(1 + (h/w)^2) - h/w (2D crossed strings) by at most h/l.",
                     {positiveParam("h", 1.0, "wall height"), positiveParam("w", 1.0, "floor width between the walls"),
                      positiveParam("l", 20.0, "length along x"),
                      integerParam("n", 20, 1, 10000, "facets along the length")},
                     buildCanyon});
        for (SceneDef& def : d)
            for (ParamSpec& c : commonParams()) def.params.push_back(std::move(c));
        return d;
    }();
    return defs;
}

std::string listOf(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

constexpr std::string_view kPrefix = "builtin:";

// Shortest text that reads back as `v`: "-0.1", not "-0.10000000000000001".
std::string formatNumber(double v) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
    return std::string(buffer.data(), result.ptr);
}

double parseValue(const std::string& spec, const ParamSpec& param, std::string_view text) {
    auto bad = [&](const std::string& why) {
        throw InputError(spec, 0,
                         "bad value for '" + param.name + "': " + why + "; " + param.name + " must be " +
                             param.rangeText());
    };
    std::string_view t = text;
    if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
    double value = 0.0;
    if (param.integer) {
        long long i = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
        if (ec == std::errc::result_out_of_range) bad("'" + std::string(text) + "' is out of range");
        if (ec != std::errc{} || end != t.data() + t.size())
            bad("expected an integer, got '" + std::string(text) + "'");
        value = static_cast<double>(i);
    } else {
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (ec == std::errc::invalid_argument || end != t.data() + t.size())
            bad("expected a number, got '" + std::string(text) + "'");
        if (ec == std::errc::result_out_of_range || !std::isfinite(value))
            bad("'" + std::string(text) + "' is not a finite double");
    }
    if (!param.inRange(value)) bad(formatNumber(value) + " is out of range");
    return value;
}

}  // namespace

std::vector<BuiltinSceneInfo> builtinScenes() {
    std::vector<BuiltinSceneInfo> infos;
    for (const SceneDef& def : sceneDefs()) {
        BuiltinSceneInfo info{def.name, def.description, {}};
        for (const ParamSpec& p : def.params)
            info.params.emplace_back(
                p.name, "default " + p.defaultText + "; " + p.meaning + " (" + p.rangeText() + ")");
        infos.push_back(std::move(info));
    }
    return infos;
}

bool isBuiltinSpec(const std::string& spec) { return spec.starts_with(kPrefix); }

Scene makeBuiltinScene(const std::string& spec) {
    if (!isBuiltinSpec(spec))
        throw InputError(spec, 0,
                         "not a built-in scene (expected builtin:NAME or builtin:NAME?key=value&...)");
    const std::string_view body = std::string_view(spec).substr(kPrefix.size());
    const size_t question = body.find('?');
    const std::string name(body.substr(0, question));

    const SceneDef* def = nullptr;
    std::vector<std::string> names;
    for (const SceneDef& d : sceneDefs()) {
        names.push_back(d.name);
        if (d.name == name) def = &d;
    }
    if (!def)
        throw InputError(spec, 0, "unknown built-in scene '" + name + "'; valid names: " + listOf(names));

    std::vector<std::string> keys;
    for (const ParamSpec& p : def->params) keys.push_back(p.name);
    Params params;
    std::map<std::string, bool> given;
    if (question != std::string_view::npos) {
        std::string_view query = body.substr(question + 1);
        for (;;) {
            const size_t amp = query.find('&');
            const std::string_view item = query.substr(0, amp);
            const size_t eq = item.find('=');
            const std::string key(item.substr(0, eq));
            if (item.empty())
                throw InputError(spec, 0, "empty parameter (expected key=value pairs separated by '&')");
            const ParamSpec* param = nullptr;
            for (const ParamSpec& p : def->params)
                if (p.name == key) param = &p;
            if (!param) {
                throw InputError(spec, 0,
                                 "unknown parameter '" + key + "' for builtin:" + name +
                                     "; valid parameters: " + listOf(keys));
            }
            if (eq == std::string_view::npos || eq + 1 == item.size())
                throw InputError(spec, 0,
                                 "parameter '" + key + "' has no value (expected " + key + "=VALUE)");
            if (given[key]) throw InputError(spec, 0, "parameter '" + key + "' is given twice");
            given[key] = true;
            params.set(key, parseValue(spec, *param, item.substr(eq + 1)));
            if (amp == std::string_view::npos) break;
            query = query.substr(amp + 1);
        }
    }
    for (const ParamSpec& p : def->params)
        if (!params.has(p.name) && p.defaultValue) params.set(p.name, *p.defaultValue);

    SceneBuilder builder(spec);
    builder.fixOrigin({params.real("tx"), params.real("ty"), params.real("tz")});
    Geometry geometry(builder, params.real("scale"));
    def->build(params, geometry);
    return builder.build();
}

}  // namespace ff
