// One receiver's item buffer with everything needed to inspect it and to reduce it again without the
// scene or GL: what `formfactor dump` and `compute --dump-item-buffers` write as OpenEXR
// (exr/item_buffer_exr.h) and what `formfactor reduce` and the golden tests read back.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "raster/delta_form_factors.h"
#include "raster/item_buffer.h"

namespace ff {

struct ItemBufferDump {
    ItemBufferLayout layout;  // from ItemBufferLayout::hemicube or ::plane (so cachedTable finds its table)
    DeltaRule rule = DeltaRule::Exact;
    std::vector<uint32_t> ids;   // layout.width × layout.height, row 0 at the bottom (GL order); kNoPatch, kBackFace
    std::vector<float> depth;    // same shape: distance from the eye along the face's forward axis (scene
                                 // units), +inf where nothing was hit
    Vec3 point{0.0};             // receiver, absolute scene coordinates (after any nudge off a patch it lay on)
    Vec3 normal{0.0, 0.0, 1.0};  // its unit normal
    double eyeOffset = 0.0;      // the eye sat this far above the point along the normal (scene units)
    std::string backend;         // "egl-surfaceless", "egl-device", "osmesa", "cpu-reference", ...
    std::string renderer;        // GL_RENDERER, or empty
    std::string sceneSource;     // file path or builtin:... spec
    std::string sceneHash;       // sceneHashString (core/scene_hash.h)
    size_t patchCount = 0;       // entries of the row
    int receiverIndex = -1;      // index among compute's receivers; -1 for a point given with --at
};

const char* projectionMethodName(ProjectionMethod method);  // "hemicube", "plane"
const char* deltaRuleName(DeltaRule rule);                  // "exact", "centre"

// Throws InputError(where, ...) unless ids and depth have the layout's size and every id is a patch
// (< patchCount), kNoPatch or kBackFace.
void checkItemBufferDump(const ItemBufferDump& dump, const std::string& where);

// The row F(dA -> patch k), k < patchCount, from the stored IDs and cachedTable(layout, rule): the same
// reduceItemBuffer call, on the same IDs and table, as the estimator that rendered them, so the row is
// bit-identical to the one `formfactor point` prints.
std::vector<double> reduceItemBufferDump(const ItemBufferDump& dump);

}  // namespace ff
