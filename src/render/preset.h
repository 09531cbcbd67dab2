// What `render` does with a scene unless told otherwise: its lights, materials and camera.
//  - The built-in Cornell box (builtin:cornell, with or without blocks=1) in its classic colours, the
//    RGB values of Morgan McGuire's Computer Graphics Archive (CornellBox-Original.mtl, 2017): white
//    floor, ceiling, back wall and blocks (0.725, 0.71, 0.68), red left wall (0.63, 0.065, 0.05),
//    green right wall (0.14, 0.45, 0.091); its light cut out of the ceiling where the original stands
//    (x 0.383..0.617, y 0.406..0.594 of the room, from 213..343 × 227..332 mm of 556 × 559 mm), as the
//    surface `light` emitting (17, 12, 4) with reflectance 0.78; the camera on the axis of the open
//    side, level, with a 40° field of view.
//  - Any other scene white (reflectance 0.75 in every channel), lit by its highest downward-facing
//    surface (area-weighted normal z below -0.5, the greatest area-weighted height: a ceiling) with
//    emission (1, 1, 1), or by the highest surface where none faces down; the camera looks at the
//    bounding box's centre from the front (-y), 30° to the right and 25° up, z up, 40°.
#pragma once
#include <string>
#include <vector>

#include "core/scene.h"
#include "render/materials.h"
#include "render/mesh.h"

namespace ff {

struct RenderPreset {
    std::string name;                    // "cornell" or "default"
    std::vector<SurfaceCutout> cutouts;  // for refineScene
    Vec3 viewDirection{0.0, -1.0, 0.0};  // from the target towards the eye
    Vec3 up{0.0, 0.0, 1.0};
    double fovY = 40.0;
};

RenderPreset renderPreset(const Scene& scene);

// The preset's materials for the refined scene (its surfaces include the cutouts').
Materials presetMaterials(const RenderPreset& preset, const Scene& refined);

}  // namespace ff
