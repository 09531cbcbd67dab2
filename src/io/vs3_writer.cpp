// .vs3 writer and the split of general polygons into View3D's triangles and convex quadrilaterals.
// The layout follows the manual's examples (View3D 3.2 manual, jasondegraw/View3D examples/*.vs3);
// numbers are the shortest round-trip decimals (std::to_chars) instead of the examples' fixed digits.
#include "io/vs3_writer.h"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string_view>

#include "core/error.h"
#include "core/polygon.h"
#include "core/validate.h"
#include "io/scene_loader.h"

namespace ff {

namespace {

std::string number(double v) {
    if (v == 0.0) v = 0.0;  // no "-0"
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string oneWord(const std::string& name) {
    std::string w;
    for (const char c : name) {
        const bool separator =
            c == ' ' || c == '\t' || c == ',' || c == '=' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
        w.push_back(separator ? '_' : c);
    }
    if (w.empty()) return "surface";
    if (w[0] == '!' || w[0] == '/' || w[0] == '*') w.insert(w.begin(), '_');
    return w;
}

std::string oneLine(const std::string& text) {
    std::string t = text;
    for (char& c : t)
        if (c == '\n' || c == '\r') c = ' ';
    return t;
}

// Pieces of one polygon that View3D accepts, as indices into it.
std::vector<std::vector<int>> view3dPieces(const Patch& patch) {
    const std::vector<Vec3>& p = patch.vertices;
    const int n = static_cast<int>(p.size());
    const bool convex = findReflexVertex(p) < 0;
    std::vector<std::vector<int>> pieces;
    if (n == 3 || (n == 4 && convex)) {
        std::vector<int> all(static_cast<size_t>(n));
        for (int k = 0; k < n; ++k) all[size_t(k)] = k;
        pieces.push_back(all);
    } else if (convex) {
        int k = 1;
        for (; k + 2 <= n - 1; k += 2) pieces.push_back({0, k, k + 1, k + 2});
        if (k + 1 <= n - 1) pieces.push_back({0, k, k + 1});
    } else {
        for (const auto& t : triangulatePolygon(p, patch.normal)) pieces.push_back({t[0], t[1], t[2]});
    }
    // Collinear runs can leave a fan piece without area: it carries nothing, View3D would reject it.
    double diameter = 0.0;
    for (const Vec3& a : p)
        for (const Vec3& b : p) diameter = std::max(diameter, length(a - b));
    std::vector<std::vector<int>> kept;
    double area = 0.0;
    for (const auto& piece : pieces) {
        std::vector<Vec3> q;
        for (const int k : piece) q.push_back(p[size_t(k)]);
        const double a = length(areaVector(q));
        if (a <= 1e3 * kZeroAreaTolerance * diameter * diameter) continue;
        area += a;
        kept.push_back(piece);
    }
    // The pieces tile the polygon: their areas add up to its area to rounding.
    FF_CHECK(std::abs(area - patch.area), <=, 1e-9 * patch.area);
    return kept;
}

}  // namespace

std::string formatVs3(const Vs3Model& model) {
    const Vs3Controls& c = model.controls;
    std::string out;
    // Appended piece by piece: `"literal" + std::string` trips GCC 12's false -Wrestrict at -O3.
    auto add = [&out](std::initializer_list<std::string_view> parts) {
        for (const std::string_view p : parts) out.append(p);
    };
    add({"T ", oneLine(model.title), "\n"});
    add({"C eps=", number(c.eps),
         " maxU=", std::to_string(c.maxU),
         " maxO=", std::to_string(c.maxO),
         " minO=", std::to_string(c.minO),
         " row=",  std::to_string(c.row),
         " col=",  std::to_string(c.col),
         " encl=", std::to_string(int(c.encl)),
         " emit=", std::to_string(int(c.emit)),
         " out=",  std::to_string(c.out),
         " list=", std::to_string(c.list)});
    if (c.prjD) add({" prjD=1"});
    add({"\nF 3\n", "!  #  x y z\n"});
    for (size_t k = 0; k < model.vertices.size(); ++k) {
        const Vec3& v = model.vertices[k];
        add({"V ", std::to_string(k + 1), " ", number(v.x), " ", number(v.y), " ", number(v.z), "\n"});
    }
    add({"!  #  v1 v2 v3 v4 base cmb emit name\n"});
    FF_CHECK(model.surfaces.size(), ==, model.scene.patches.size());
    for (size_t k = 0; k < model.surfaces.size(); ++k) {
        const Vs3Surface& s = model.surfaces[k];
        const std::vector<int>& ids = model.scene.patches[k].vertexIds;
        FF_CHECK(ids.size(), >=, 3u);
        FF_CHECK(ids.size(), <=, 4u);
        out.push_back(vs3TypeLetter(s.type));
        add({" ", std::to_string(k + 1)});
        for (const int id : ids) add({" ", std::to_string(id + 1)});
        if (ids.size() == 3) add({" 0"});
        add({" ", std::to_string(s.base), " ", std::to_string(s.cmb), " ", number(s.emit), " ", oneWord(s.name), "\n"});
    }
    add({"End of data\n"});
    return out;
}

void writeVs3(const std::string& path, const Vs3Model& model) {
    writeFileAtomically(path, formatVs3(model));
}

Vs3Model vs3ModelFromScene(const Scene& scene, double emissivity) {
    Vs3Model model;
    model.title = "formfactor: " + scene.source;
    SceneBuilder builder(scene.source);
    for (const Vec3& v : scene.vertices) {
        const Vec3 absolute = scene.origin + v;
        model.vertices.push_back(absolute);
        builder.addVertex(absolute);
    }
    for (const bool obstructions : {false, true}) {
        for (const Patch& patch : scene.patches) {
            if (patch.obstruction != obstructions) continue;
            const std::string name = oneWord(scene.surfaces[size_t(patch.surface)]);
            int first = 0;
            for (const std::vector<int>& piece : view3dPieces(patch)) {
                std::vector<int> ids;
                for (const int k : piece) ids.push_back(patch.vertexIds[size_t(k)]);
                Vs3Surface s;
                s.type = obstructions ? Vs3Type::Obstruction : Vs3Type::Surface;
                s.emit = emissivity;
                s.name = name;
                s.line = patch.line;
                const int number = static_cast<int>(model.surfaces.size()) + 1;
                if (first == 0)
                    first = number;
                else if (!obstructions)
                    s.cmb = first;
                builder.addPatch(ids, builder.surface(name), patch.line, obstructions);
                model.surfaces.push_back(s);
            }
        }
    }
    model.scene = builder.build();
    // What reading the scene warned about (non-planar polygons projected) stays with the model.
    model.scene.warnings.insert(model.scene.warnings.begin(), scene.warnings.begin(), scene.warnings.end());
    return model;
}

}  // namespace ff
