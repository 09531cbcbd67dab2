// Writing View3D .vs3 input files (format F 3), so any scene can be handed to View3D 3.2 unchanged.
#pragma once
#include <string>

#include "core/scene.h"
#include "io/vs3_reader.h"

namespace ff {

// Emissivity given to surfaces of scenes that have none (OBJ, builtin:): black as View3D allows it
// (it clamps emissivities to [0.001, 0.999]); formfactor's factors are those of black surfaces, and
// View3D uses emissivities only with emit=1.
inline constexpr double kVs3DefaultEmissivity = 0.999;

// The .vs3 text of a model: T, C (every control), F 3, V records (coordinates in the shortest
// decimal form that reads back to the same double, so readVs3 gets the same bits; View3D itself
// reads them as float), the surfaces, "End of data". Names are written as one word: blanks, commas
// and '=' become '_', a leading ! / or * gets a '_' in front (View3D keeps only their first 11 characters
// in its reports; formfactor keeps them whole).
std::string formatVs3(const Vs3Model& model);

// formatVs3 into `path`, atomically (no file is left behind on failure). Throws InputError.
void writeVs3(const std::string& path, const Vs3Model& model);

// A model of any scene, one View3D surface per patch where the patch is a triangle or a convex
// quadrilateral. Other patches are split, since View3D takes nothing else: a convex polygon into a fan
// of quadrilaterals (v0, vk, vk+1, vk+2) and a last triangle, a concave one into ear-clipped triangles
// (core/polygon.h); pieces of zero area (collinear vertices) are left out. The first piece is an S
// surface, the others are combined into it with cmb, so View3D's output has one row per patch in
// patch order. Obstruction patches (Patch::obstruction) become O surfaces after all the others
// (their pieces uncombined: they only block); readVs3 of the result therefore lists them last.
// Surface names are the patch's surface label; every surface gets `emissivity`; the title names the
// scene's source; the controls are View3D's defaults; the scene's warnings stay in model.scene.warnings.
Vs3Model vs3ModelFromScene(const Scene& scene, double emissivity = kVs3DefaultEmissivity);

}  // namespace ff
