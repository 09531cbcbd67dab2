// View3D's vertex/surface input format (.vs3, "F 3"), after the View3D 3.2 manual (Walton, NIST;
// doc/view3d-manual.tex of jasondegraw/View3D) and the behaviour of its reader (NREL/View3D-3.2
// src/getdat.c), with our own parser so every error names file:line.
//
// Records are keyed by the first character of a line (any case):
//   T title        the rest of the line (the last T wins, as in View3D)
//   C name=value   controls, separated by blanks, '=' or ','; names any case: eps maxU maxO minO row col
//                  encl emit out list prjD
//   F 3            geometry format; F 3a (BLAST surfaces) is refused. A file without F reads as F 3,
//                  as View3D reads it (files written by energyplus-viewfactors have no F line).
//   V n x y z      vertex n (1, 2, ... in order)
//   S|M|N n v1 v2 v3 v4 base cmb emit name
//                  surface n (1, 2, ... in order): vertices counter-clockwise seen from the front, v4 = 0
//                  for a triangle, quadrilaterals convex; base: the surface it is a subsurface (S) or
//                  mask/null (M, N) of; cmb: the earlier surface it is combined with; emit: emissivity;
//                  name: one word. S normal, M mask (faces its base, sees only it), N null (a hole in
//                  its base), O obstruction only.
//   O n v1 v2 v3 v4 [base cmb emit name]
//                  obstruction-only surface; View3D reads only the vertices, so the rest is optional
//                  (a name becomes the patch's surface label); all O surfaces follow the S/M/N ones.
//   E..., *        end of data: nothing after it is read (a word starting with E, like "End of data")
//   ! /            comment to the end of the line, also after data; X (coordinate transform) lines
//                  are skipped, as View3D skips them.
// Separators are blanks, tabs and commas. Differs from View3D in refusing what it would only warn
// about or silently misread: an unknown record or control word, extra words after a record, a
// record's fields spread over several lines, a vertex used before its V line, NaN or infinite
// numbers; all are InputErrors naming file, line and problem. Emissivities are kept as written (View3D
// clamps them to [0.001, 0.999] when it reads them; io/view3d.h clamps them where it uses them).
// Checked as View3D checks: numbering in sequence, vertex indices in range, non-planar, degenerate or
// non-convex polygons (core/validate.h), base and cmb pointing at an earlier surface of the right type
// (a subsurface's base may also be an O surface, which View3D allows), no chained combinations,
// subsurfaces coplanar with their base, inside it and facing its way (masks and nulls the opposite
// way), col only with row, row and col within the surfaces. A mask or null whose base is itself a
// subsurface is refused: View3D 3.2's post-processing gets its areas wrong (see io/view3d.h).
#pragma once
#include <istream>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

// The C record; defaults are View3D 3.2's.
struct Vs3Controls {
    double eps = 1e-4;  // convergence of View3D's adaptive and obstructed integrations
    int maxU = 12;      // maximum recursion levels, unobstructed (ALI)
    int maxO = 8;       // maximum recursion levels, obstructed
    int minO = 0;       // minimum recursion levels, obstructed
    int row = 0;        // 1-based: compute only this row (0: all)
    int col = 0;        // 1-based: with row, only this entry (0: the whole row)
    bool encl = false;  // the surfaces form an enclosure: normalise rows to 1 (NormAF)
    bool emit = false;  // include the emissivities (Hottel's script-F, total interchange areas)
    int out = 0;        // output file: 0 text, 1 binary (float32)
    int list = 0;       // View3D's log verbosity 0..3 (kept for round trips; formfactor writes no log)
    int prjD = 0;       // View3D's "reverse projections" switch (kept for round trips)
};

enum class Vs3Type { Surface, Mask, Null, Obstruction };  // S, M, N, O

char vs3TypeLetter(Vs3Type t);

struct Vs3Surface {
    Vs3Type type = Vs3Type::Surface;
    int base = 0;         // View3D number (1-based) of the base surface; 0: none
    int cmb = 0;          // View3D number (1-based) of the surface this one is combined into; 0: none
    double emit = 0.999;  // emissivity as written (O surfaces: as written, or this default)
    std::string name;     // one word; also the patch's surface label in `scene`
    int line = 0;         // source line
};

// A .vs3 file: surface k (0-based) is scene.patches[k], View3D's surface k + 1; O surfaces are the
// last ones and carry Patch::obstruction. `vertices` are the V records as parsed, absolute (the scene
// stores them relative to its origin); scene vertex k is V record k + 1.
struct Vs3Model {
    Scene scene;
    Vs3Controls controls;
    std::vector<Vs3Surface> surfaces;
    std::vector<Vec3> vertices;
    std::string title;
    std::vector<std::string> warnings;  // what View3D would warn about (eps out of its useful range)
};

// Throws InputError (file, line, problem).
Vs3Model readVs3(const std::string& path, const ReadOptions& options = {});
Vs3Model parseVs3(std::istream& in, const std::string& source, const ReadOptions& options = {});

// True when `path` ends in .vs3 (any case).
bool isVs3Path(const std::string& path);

}  // namespace ff
