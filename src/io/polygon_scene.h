// A scene from polygons held in memory (the Python module's NumPy arrays): one patch per polygon, in
// order, vertices counter-clockwise seen from the front, in scene units. Vertices at exactly the same
// position share an id, as an OBJ file's shared indices do (the hemicube's vertex receivers render a
// shared vertex once). Each polygon is validated as a file's face (core/validate.h): messages name
// `source` and the polygon's 1-based number as the line ("polygons:3: zero area ..."), and non-planar
// polygons are projected with a warning unless options.strictPlanarity.
#pragma once
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/vec.h"

namespace ff {

// `surfaces`: empty (every patch on the surface "default", as an OBJ file without o/g names) or one
// label per polygon (polygons with the same label are one surface, in order of first use).
// Throws InputError for no polygons, a label count other than the polygon count, or a bad polygon.
Scene polygonScene(const std::vector<std::vector<Vec3>>& polygons, const std::vector<std::string>& surfaces,
                   const ReadOptions& options = {}, const std::string& source = "polygons");

}  // namespace ff
