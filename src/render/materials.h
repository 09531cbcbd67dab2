// What each surface of a scene does with light: a diffuse reflectance and an emitted radiosity per
// colour channel (linear RGB). The materials file (--materials FILE.csv) sets them per surface label:
//   surface,r,g,b,emission_r,emission_g,emission_b
//   left,0.63,0.065,0.05,0,0,0
// The header names the seven columns, in any order; the CSV rules are the boundary file's
// (solve/csv_table.h). Reflectances in [0, 1), emissions >= 0 (any unit: the image is exposed after the
// solve). Surfaces the file leaves out keep what they had.
#pragma once
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene.h"

namespace ff {

using Rgb = glm::dvec3;  // linear RGB

// Rec. 709's luminance of a linear RGB value.
inline double luminance(const Rgb& c) {
    return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

struct Material {
    Rgb reflectance{0.75};
    Rgb emission{0.0};
    int line = 0;  // the materials file's line that set it; 0 for a default
};

// Per surface, in Scene::surfaces order.
struct Materials {
    std::string source;  // the file that set them last, for messages
    std::vector<Material> surfaces;
};

// Sets the surfaces the file names. Throws InputError(source, line, problem) for a bad header, a row
// with another number of fields, an unknown surface (the message lists the scene's), a surface given
// twice, a field that is not a finite number, a reflectance outside [0, 1), a negative emission.
void applyMaterials(Materials& materials, std::string_view text, const std::string& source, const Scene& scene);
// The same from a file; InputError naming the path when it cannot be read.
void readMaterials(Materials& materials, const std::string& path, const Scene& scene);

// --lights: the named surfaces emit `emission` and no other surface does. Throws
// InputError::ofParameter("lights", ...) for an unknown name.
void setLights(Materials& materials, const std::vector<std::string>& names, const Scene& scene,
               const Rgb& emission = Rgb{1.0});

// Per patch: the material of its surface. Throws InputError(source, 0, ...) where nothing that takes part
// emits (the image would be black).
struct PatchMaterials {
    std::vector<Rgb> reflectance, emission;
};
PatchMaterials patchMaterials(const Materials& materials, const Scene& scene);

}  // namespace ff
