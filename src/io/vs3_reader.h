// View3D's vertex/surface input format (.vs3), read as View3D 3.2 reads it: the View3D 3.2 manual
// (Walton, NIST; doc/view3d-manual.tex of jasondegraw/View3D) for what the records mean, NREL/View3D-3.2
// src/getdat.c and misc.c for how View3D reads them and what it refuses; docs/view3d.md lists every
// record and control word and what formfactor does with it. Every error names file:line.
//
// View3D reads words, not lines (io/vs3_words.h): lines end at LF, CRLF or CR; words are separated by
// blanks, tabs and commas; ! or / starting a word comments out the rest of its line; * starting a word
// ends the data. A record is named by the first letter of the first word on a line (any case):
//   T title        the rest of the line, as written (the last T wins)
//   C name=value   controls (io/vs3_controls.h): eps maxU maxO minO row col encl emit out list prjD
//   F 3 | F 3a     the geometry format, for the whole file wherever the record is (the last F wins).
//                  Without one a file reads as F 3 (energyplus-viewfactors writes none).
//   V n x y z      F 3: vertex n (1, 2, ... in order)
//   S|M|N n v1 v2 v3 v4 base cmb emit name
//                  F 3: surface n (1, 2, ... in order): vertices counter-clockwise seen from the front,
//                  v4 = 0 for a triangle, quadrilaterals convex; base: the surface it is a subsurface
//                  (S) or mask/null (M, N) of; cmb: the earlier surface it is combined with; emit:
//                  emissivity; name: one word. S normal, M mask (faces its base, sees only it), N null
//                  (a hole in its base), O obstruction only.
//   O n v1 v2 v3 v4 [base cmb emit name]
//                  F 3: obstruction-only surface. View3D reads only the vertices; a name after them
//                  becomes the patch's surface label, base and cmb are ignored (warned when not 0).
//                  All O surfaces follow the S, M and N ones.
//   S|M|N n shape base cmb emit name, then on the next line  x y z azimuth tilt  dimensions
//   O n shape, then on the next line  x y z azimuth tilt  dimensions
//                  F 3a (BLAST surfaces): shape R (rectangle; dimensions: width height, from the lower
//                  left corner x y z seen from the front), T or Q (3 or 4 vertices x y in the surface's
//                  plane, counter-clockwise seen from the front). The plane: origin x y z, azimuth of
//                  its front normal clockwise from +y (north), tilt from facing up (0) through vertical
//                  (90) to facing down (180) (io/vs3_blast.h; getdat.c GetVS3Da). Each surface has
//                  vertices of its own; V records are ignored.
//   X ...          coordinate transformation: skipped, as View3D skips it
//   E..., *        end of data: nothing after it is read (a word starting with E, like "End of data")
// What View3D accepts with a warning, or without one, and goes on, is accepted here with a warning in
// Scene::warnings: an unknown record (the line is skipped) or control word, words after a record's
// last field (ignored, as View3D ignores them), a F 3 record whose fields run over several lines, a
// missing surface name at the end of the data, non-planar polygons (projected onto their best-fit
// plane by SceneBuilder::build with the distance off plane; an InputError with
// ReadOptions::strictPlanarity). Emissivities are kept as written (View3D clamps them to
// [0.001, 0.999] when it reads them; io/view3d.h clamps them where it uses them). Refused as View3D
// refuses them: numbering out of sequence, vertex indices out of range, degenerate or non-convex
// polygons (core/validate.h), base and cmb pointing at an earlier surface of the right type (a
// subsurface's base may also be an O surface, which View3D allows), chained combinations, subsurfaces
// off the plane of their base, outside it or facing the wrong way (masks and nulls the opposite way),
// col without row, row and col beyond the surfaces, a number that is not one. Refused although View3D
// reads them: NaN or infinite numbers, a vertex used before its V record (View3D computes with zeros
// then), a mask or null without a base (View3D 3.2 skips its own check when base is 0 and writes zero
// factors) or whose base is itself a subsurface (View3D 3.2's post-processing gets their areas wrong,
// see io/view3d.h).
#pragma once
#include <istream>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

// The C record; defaults are View3D 3.2's.
struct Vs3Controls {
    double eps = 1e-4;  // convergence of the integration: eps, or the smallest of eps, epsu, epso given
    int maxU = 12;      // maximum recursion levels, unobstructed (ALI), at least 4
    int maxO = 8;       // maximum recursion levels, obstructed, at least 4
    int minO = 0;       // minimum recursion levels, obstructed
    int row = 0;        // 1-based: compute only this row (0: all)
    int col = 0;        // 1-based: with row, only this entry (0: the whole row)
    bool encl = false;  // the surfaces form an enclosure: normalise rows to 1 (NormAF)
    bool emit = false;  // include the emissivities (Hottel's script-F, total interchange areas)
    int out = 0;        // output file: 0 text, 1 binary (float32)
    int list = 0;       // View3D's log verbosity (kept for round trips; formfactor writes no log)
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
// last ones and carry Patch::obstruction. `vertices` are scene vertex k, absolute (the scene stores
// them relative to its origin): the V records as parsed (F 3) or each F 3a surface's corners in file
// order, then the vertices that projecting a non-planar polygon moved (SceneBuilder::build), so a
// patch's vertexIds index here. What View3D would warn about and more (see above) is in
// scene.warnings, one "file:line: message" each.
struct Vs3Model {
    Scene scene;
    Vs3Controls controls;
    std::vector<Vs3Surface> surfaces;
    std::vector<Vec3> vertices;
    std::string title;
};

// Throws InputError (file, line, problem).
Vs3Model readVs3(const std::string& path, const ReadOptions& options = {});
Vs3Model parseVs3(std::istream& in, const std::string& source, const ReadOptions& options = {});

// True when `path` ends in .vs3 (any case).
bool isVs3Path(const std::string& path);

}  // namespace ff
