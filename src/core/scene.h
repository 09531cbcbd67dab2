// A scene: planar polygonal patches in double precision, stored relative to the scene's own origin
// (the centre of its bounding box unless a builder fixed it), so a scene translated by 1e6 keeps its
// digits. Absolute position of a vertex = origin + vertices[k].
#pragma once
#include <string>
#include <unordered_map>
#include <vector>

#include "core/vec.h"

namespace ff {

struct Patch {
    std::vector<Vec3> vertices;  // counter-clockwise seen from the front; relative to Scene::origin
    std::vector<int> vertexIds;  // indices into Scene::vertices (shared vertices share an id)
    Vec3 normal{0.0};            // unit front normal
    double area = 0.0;
    Vec3 centroid{0.0};          // area centroid, relative to Scene::origin
    double radius = 0.0;         // bounding sphere radius around the centroid
    int surface = 0;             // index into Scene::surfaces
    int line = 0;                // source line of the face (0 for built-in scenes)
    // Obstruction only (View3D's `O` surfaces): blocks views between other patches but is no source or
    // receiver of its own. Integrators that honour it give it zero rows and columns; the View3D
    // post-processing (io/view3d.h) drops its row and column.
    bool obstruction = false;
    // Coincident geometry (core/coincidence.h), found when the scene is built.
    int base = -1;                 // the patch this one lies on (coplanar, same facing, inside it), or -1
    int layer = 0;                 // 0 for a patch on no base, else its base's layer + 1
    std::vector<int> subsurfaces;  // the patches whose base this is
    std::vector<int> twins;        // coplanar patches facing the other way that overlap this one
};

// What core/coincidence.h found in a scene.
struct CoincidenceSummary {
    size_t twinPairs = 0;        // back-to-back pairs (each face exchanges only with its own side)
    size_t subsurfaces = 0;      // patches lying on a base (the base's factors become its net part's)
    size_t explicitBases = 0;    // of those, the ones the file named (.vs3 base)
    size_t duplicates = 0;       // same polygon twice, same facing: the first one's net part is empty
    size_t partialOverlaps = 0;  // same facing, overlapping, neither inside the other: no meaning, reported
    bool any() const { return twinPairs + subsurfaces + partialOverlaps > 0; }
};

struct Scene {
    std::string source;  // file path or the builtin:... spec, used in messages
    Vec3 origin{0.0};
    std::vector<Vec3> vertices;         // relative to origin
    std::vector<Patch> patches;         // numbered 0.. in file order
    std::vector<std::string> surfaces;  // surface labels (OBJ o/g names); Patch::surface indexes here
    // What the readers and the builder accepted but changed or could not make sense of, one line each,
    // naming file and line (non-planar polygons projected, degenerate facets dropped, unknown words).
    std::vector<std::string> warnings;
    CoincidenceSummary coincidence;
};

// How the readers (io/) treat what they can read in more than one way.
struct ReadOptions {
    bool strictPlanarity = false;  // refuse non-planar polygons instead of projecting them (SceneBuilder)
    double weldTolerance = -1.0;   // STL: vertices closer than this are one (scene units); < 0: the default
};

// Builds a Scene and validates every polygon (core/validate.h). Throws InputError naming the source
// and the line of the offending face.
class SceneBuilder {
public:
    explicit SceneBuilder(std::string source);

    // Coordinates added from now on are relative to `origin` (exact for built-in scenes far from 0).
    // Without it, build() picks the bounding-box centre and subtracts it.
    void fixOrigin(const Vec3& origin);

    // Non-planar polygons (a vertex more than kPlanarityTolerance of the polygon's size off its plane):
    // by default each is projected onto its best-fit plane (Newell's normal through the vertex mean)
    // with a warning in Scene::warnings that gives the largest distance; strict: InputError instead.
    void setStrictPlanarity(bool strict) { strictPlanarity_ = strict; }
    // A warning the reader found (file:line: message), carried into Scene::warnings.
    void warn(int line, const std::string& message);

    // Returns the surface index; an existing name is reused.
    int surface(const std::string& name);
    // Throws on NaN/Inf. Returns the vertex id.
    int addVertex(const Vec3& position, int line = 0);
    // ids index the vertices added so far; throws on fewer than 3 ids or an id out of range.
    // `obstruction`: see Patch::obstruction.
    void addPatch(const std::vector<int>& ids, int surface, int line = 0, bool obstruction = false);
    // The patch `sub` (0-based, in addPatch order) lies on `base`, as a file states it (.vs3 base).
    void setBase(size_t sub, size_t base);

    const std::string& source() const { return source_; }
    size_t vertexCount() const { return vertices_.size(); }
    size_t patchCount() const { return faces_.size(); }

    // Validates all patches (planarity, area, repeated vertices, self-intersection) and computes
    // normals, areas, centroids. Throws InputError for a scene with no patches.
    Scene build();

private:
    struct Face {
        std::vector<int> ids;
        int surface;
        int line;
        bool obstruction;
        int base = -1;
    };
    std::string source_;
    bool strictPlanarity_ = false;
    bool originFixed_ = false;
    std::vector<std::string> warnings_;
    Vec3 origin_{0.0};
    std::vector<Vec3> vertices_;
    std::vector<Face> faces_;
    std::vector<std::string> surfaces_;
    std::unordered_map<std::string, int> surfaceIndex_;
};

}  // namespace ff
