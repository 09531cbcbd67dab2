// Wavefront OBJ reader for polygonal scenes: our own small parser, so every error names file:line.
// Supported: `v x y z [w]` (w ignored; `v x y z r g b` vertex colours are accepted and ignored),
// `f i j k ...` with `i`, `i/t`, `i/t/n`, `i//n` (only i is used; negative indices count back from the
// last vertex defined so far), `o name` / `g name` (set the surface label of the faces that follow;
// faces before any o/g go to surface "default"), `usemtl name` (sets the label instead, the same way,
// but only in a file without any o/g: many exporters group faces by material alone, and where both are
// written the o/g groups are the objects), comments `#` (also after data), `\` line continuation, CRLF
// line endings. Ignored: vn vt vp s mtllib l p and the render attributes (lod, bevel, c_interp,
// d_interp, usemap, maplib, shadow_obj, trace_obj, mg). Free-form geometry (cstype, curv, surf, ...)
// and unknown keywords are errors, so no geometry is ever dropped silently.
// Every face becomes one patch, numbered 0.. in file order; OBJ vertex k (1-based) is Scene vertex k-1.
#pragma once
#include <istream>
#include <string>

#include "core/scene.h"

namespace ff {

// Reads and validates the scene in `path` (coordinates in scene units). Throws InputError.
Scene readObj(const std::string& path, const ReadOptions& options = {});

// The same from a stream; `source` names it in messages.
Scene parseObj(std::istream& in, const std::string& source, const ReadOptions& options = {});

}  // namespace ff
