// STL (stereolithography) reader, ASCII and binary: one triangular patch per facet, in file order.
// Binary: 80-byte header (ignored), uint32 little-endian facet count, 50 bytes per facet (float32
// normal, 3 float32 vertices, uint16 attribute, ignored). ASCII: `solid [name]`, then per facet
// `facet normal nx ny nz` `outer loop` `vertex x y z` ×3 `endloop` `endfacet`, then `endsolid [name]`;
// several solids per file, any whitespace (CRLF, tabs), keywords in any case.
// Binary or ASCII is decided by content, not by the first word: a file that begins with `solid` is read
// as ASCII only if it is all text (many CAD exporters begin binary headers with "solid"), and a text
// file that fails to parse as ASCII is read as binary when 84 + 50·count equals its size.
// Surfaces: each ASCII solid's name (an unnamed solid: the file stem when it is the file's only solid,
// else "solidK", K its 1-based position); a binary file is one surface, the file stem ("part" for
// part.stl). Solids of the same name share a surface.
// Coordinates become doubles: ASCII digits as written, binary float32 values exactly (float32 is the
// format's, not ours). The scene's origin is the centre of the bounding box of all facets.
// Geometry: vertices are counter-clockwise seen from outside, formfactor's front; the stored normal is
// not used, but a warning counts the facets whose non-zero normal points against the winding (a zero
// or non-finite normal, which many exporters write, is no disagreement). Vertices are welded so that
// neighbouring facets share vertex ids (see readStl). Degenerate facets (a repeated vertex after
// welding, or zero area: core/validate.h's tolerances) are dropped with a warning naming their 1-based
// facet numbers. Errors (InputError) name the file, the line for ASCII, and the 1-based facet number.
#pragma once
#include <string>
#include <string_view>

#include "core/scene.h"

namespace ff {

// Reads the STL file `path` (coordinates in scene units). Throws InputError.
// Welding: a vertex within options.weldTolerance (scene units) of an earlier one becomes the nearest
// such (0: only equal positions); when it is < 0, the tolerance is 1e-9 of the bounding box's diagonal.
// That default joins only what is the same point: an exporter writes a vertex shared by several facets
// as the same float32 (or the same digits) each time, so its copies are bit-identical, while distinct
// float32 vertices are at least a float32 step apart (6e-8 of their coordinates), far more than 1e-9 of
// the scene except next to a coordinate plane.
Scene readStl(const std::string& path, const ReadOptions& options = {});

// The same from the file's bytes; `source` names it in messages and its stem names the surfaces.
Scene parseStl(std::string_view bytes, const std::string& source, const ReadOptions& options = {});

// True when `path` ends in .stl (any case).
bool isStlPath(const std::string& path);

}  // namespace ff
