// What View3D 3.2 does with a .vs3 model, around the integration: the scene the integrator sees, the
// post-processing of its matrix (NREL/View3D-3.2 src/view3d.c, v3main.c, viewpp.c) and the file it
// writes. In io, beside the .vs3 reader, because every rule here is View3D's reading of the
// model's surface types, bases and combinations; the generic enclosure algebra (NormAF, script-F) is
// in core/enclosure.h and the integrators know nothing of View3D.
//
// The pipeline, in View3D's order, on interchange areas AF_ij = A_i F_ij:
//  0. O (obstruction-only) surfaces have no rows or columns (they come last in a .vs3 file).
//  1. Masks and nulls (M, N with base b): View3D integrates b with the mask as an obstruction, which
//     for a mask lying on b equals b's factors minus those of the mask's area seen from b's side:
//     AF_b· −= AF_s·, AF_·b −= AF_·s, with s the mask turned to face like b (see view3dComputeScene).
//     Then the mask's row and column are zero except AF_sb = AF_bs = A_s (a mask sees only its base).
//  2. Nulls are dropped; their area is taken off their base: A_b −= A_s.
//  3. Subsurface separation (viewpp.c Separate): the base b becomes its net part b' = b − Σ_k k over
//     its subsurfaces k (S surfaces with base b; a base that is an O surface separates nothing):
//       A_b' F_b'j = A_b F_bj − Σ_k A_k F_kj,   F_jb' = F_jb − Σ_k F_jk,   A_b' = A_b − Σ_k A_k,
//     and for two bases both sides at once (inclusion–exclusion). View3D's loops over its lower
//     triangle give exactly P·AF·Pᵀ with P the matrix of these differences, which is what we compute.
//  4. Combination (viewpp.c Combine): every surface with cmb = c is merged into c: AF ← Q·AF·Qᵀ (rows
//     and columns summed, so F of the union is the area-weighted mean of the rows), areas added.
//     The merged surface keeps c's name and emissivity; View3D 3.2 leaves its emissivity vector
//     uncompacted here, so with combinations its output emissivities (and script-F) belong to
//     the wrong surfaces: we use c's own (identical whenever all emissivities are equal).
//  5. AF is made exactly symmetric, (AF + AFᵀ)/2 (View3D computes one triangle; for the exact method
//     this changes nothing, it is bitwise symmetric).
//  6. encl=1: NormAF to rows of 1 (1e-7, 100 sweeps). 7. emit=1: total interchange areas
//     (script-F), then with encl=1 NormAF to rows of ε_i (30 sweeps). Emissivities are clamped to
//     [0.001, 0.999] first, as View3D clamps them when it reads them (with a warning).
//  8. F_ij = AF_ij / A_i.
// Masks and nulls whose base is a subsurface are refused by the reader (View3D 3.2's steps 2 and 3 get
// those areas and factors wrong).
#pragma once
#include <string>
#include <vector>

#include "analytic/adaptive.h"
#include "core/enclosure.h"
#include "core/matrix.h"
#include "core/scene.h"
#include "io/view3d_file.h"
#include "io/vs3_reader.h"

namespace ff {

// The scene the integrator integrates: the model's surfaces in file order (O last, flagged
// obstruction), with M and N surfaces turned around (vertices reversed) so each faces like its base
// and stands for the part of the base it covers.
Scene view3dComputeScene(const Vs3Model& model);
// Whether the model's own scene is that scene already: no mask, null or subsurface (whose base the
// reader sets), so nothing is turned around; the integrators then take model.scene as it is.
bool modelSceneIsComputeScene(const Vs3Model& model);
// compute(scene) on the compute scene: the model's own where it is that scene (no second build, with
// its coincidence search), else view3dComputeScene(model)'s.
template <class Compute>
auto withComputeScene(const Vs3Model& model, Compute&& compute) {
    if (modelSceneIsComputeScene(model)) return compute(model.scene);
    return compute(view3dComputeScene(model));
}

// The one place `formfactor view3d` integrates: F over every surface of view3dComputeScene(model)
// (N×N with N = all surfaces, O included). adaptive: the View3D-class integrator (analytic/adaptive.h)
// with View3D's eps as its tolerance (clamped to [1e-13, 0.1]) and exact obstruction; else the exact
// method (computePairMatrix, PairMethod::Exact, unoccluded, eps unused).
Matrix computeView3DMatrix(const Vs3Model& model, double tolerance, int threads, bool adaptive = true);

// computeView3DMatrix with the adaptive integrator's obstructed test (`formfactor view3d` uses
// ObstructedTest::Element by default: View3D's own test, so that the file's eps means what it means to
// View3D) and the integrator's counts (stats.maxBound: the largest stated error of an entry, F units;
// all 0 for the exact method).
struct View3DMatrix {
    Matrix f;
    AdaptiveStats stats;
};
View3DMatrix computeView3DMatrix(const Vs3Model& model, double tolerance, int threads, ObstructedTest test);

struct View3DResult {
    View3DFile file;                    // what View3D writes (areas, F, emissivities, flags)
    std::vector<std::string> names;     // name of each output surface
    std::vector<int> outputOf;          // per model surface: its output row (0-based), -1 for O and N
    double asymmetry = 0.0;             // max |AF_ij − AF_ji| / max AF before step 5
    NormalizeResult normalization;      // encl=1 (iterations 0 otherwise)
    NormalizeResult emitNormalization;  // encl=1 and emit=1
    std::vector<std::string> warnings;
};

// Steps 0..8 on `raw` = computeView3DMatrix's matrix (F over all model surfaces). Throws InputError
// when encl=1 meets a surface that sees nothing.
View3DResult view3dPostProcess(const Vs3Model& model, Matrix raw);

// View3D with row (and col) set computes one row and writes no output file (its VIEW3D.LOG gets
// "F[row][m] = value" lines for m = 1..radiating surfaces, with "sum = ..." after a whole row). This is
// that report from the raw matrix after step 1 (masks and nulls), before any other post-processing:
// one "F[n][m] = value" line per entry (shortest round-trip decimals instead of View3D's %.8f), and
// "sum = value" for a whole row. (View3D 3.2 in row mode also leaves the columns at and beyond the row
// zero when the model has masks or nulls, a slip of its pre-pass that we do not copy.)
std::string view3dRowReport(const Vs3Model& model, const Matrix& raw);

}  // namespace ff
