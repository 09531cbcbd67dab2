// Coincident geometry: patches that lie in one plane and overlap. Real building models have two kinds,
// and formfactor gives each one meaning that every method obeys:
//   - Twins, back to back: two coplanar polygons facing opposite ways that overlap (a partition or a
//     hanging plate given by both of its faces, a View3D mask facing its base). The pair is one opaque
//     sheet of zero thickness; each face exchanges only with its own side. Where a front face and a
//     coincident back face tie, the front face wins (the raster pushes back faces of twins back by a
//     relative depth bias; the ray caster ignores a back-face hit inside a twin).
//   - Subsurfaces: a polygon lying on another, facing the same way and inside it (doors and windows on
//     their wall: a .vs3 `base`, or found here). The subsurface replaces its base where they overlap:
//     the base's row and column are those of its net part, base minus its subsurfaces, exactly as
//     View3D's post-processing defines it (io/view3d.h step 3). Ties go to the subsurface.
// A surface never hides what lies in its own plane: a segment or ray leaving a patch is not blocked by
// the patches coincident with it.
// Same-facing partial overlaps and exact duplicates have no defined meaning: they are reported.
#pragma once
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/scene.h"

namespace ff {

// Two planes coincide when every vertex of each polygon lies within this fraction of the larger
// polygon's diameter of the other's plane (or within 64 units of roundoff of the coordinates): tight
// enough that the stiff suite's plates 1e-6 apart stay two plates, loose enough for coordinates that
// went through float once (6e-8).
inline constexpr double kCoincidentPlaneTolerance = 1e-7;
// Overlap below this fraction of the smaller area is a shared edge or corner, not an overlap.
inline constexpr double kOverlapTolerance = 1e-9;
// A same-facing polygon is inside another when the overlap is within this fraction of its own area.
inline constexpr double kContainedTolerance = 1e-6;

// Finds twins and subsurfaces and records them on the patches (Patch::twins, base, subsurfaces, layer)
// and in scene.coincidence; explicit bases already set (a .vs3 `base`) are kept. Warnings (duplicates,
// partial overlaps) go to scene.warnings. O(N log N) in the patch count (a box tree over patches).
void resolveCoincidentGeometry(Scene& scene);

// The area of the part of `a` covered by `b` (both planar, coplanar within the tolerance above),
// measured in a's plane. O(m·n) triangle clips.
double coplanarOverlapArea(const Patch& a, const Patch& b);

// True when `p` (on the patch's plane, within rounding) lies inside the patch's polygon.
bool pointInPatch(const Patch& patch, const Vec3& p);

// The area each row and column of a matrix stands for after subsurface separation: a base's net area
// (its own minus its direct subsurfaces'), everything else its own area. Obstruction-only patches keep
// their area (they have no rows).
std::vector<double> separatedAreas(const Scene& scene);

// How a method's matrix counts a base's column before separation.
enum class BaseColumns {
    Whole,  // the base's whole polygon (the pair methods: exact, contour, quadrature, adaptive)
    Net,    // already the net part (the visibility methods: subsurfaces win ties in the raster and rays)
};

// Subsurface separation in place: each base b with direct subsurfaces k becomes its net part b',
//   F_b'j = (A_b F_bj − Σ_k A_k F_kj) / A_b',   and for Whole columns F_ib' = F_ib − Σ_k F_ik.
// A base whose net area vanishes (a duplicate) gets a zero row and column. Obstruction-only bases
// are left alone (they have no rows; their subsurfaces still won the ties). No-op without subsurfaces.
void separateSubsurfaces(Matrix& f, const Scene& scene, BaseColumns columns);
// What every method's matrix is made to mean, in one place: subsurface separation as above, then zero
// rows and columns for obstruction-only patches (Patch::obstruction: they block but exchange nothing;
// a method that rendered or hit them counted the energy they stop as theirs, and it is dropped).
void applySceneMeaning(Matrix& f, const Scene& scene, BaseColumns columns);
void applySceneMeaning(SparseMatrix& f, const Scene& scene, BaseColumns columns);
void zeroObstructionOnly(Matrix& f, const Scene& scene);

// Stated errors of the entries through the same combination, each term's magnitude added.
void separateErrorBounds(Matrix& bound, const Scene& scene, BaseColumns columns);
// The same on the nonzeros (rows are rebuilt; memory stays with the nonzeros).
void separateSubsurfaces(SparseMatrix& f, const Scene& scene, BaseColumns columns);

}  // namespace ff
