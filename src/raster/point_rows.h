// One row of point-to-patch form factors from an item buffer rendered on the CPU (the reference
// backend; a GL backend produces the same row from its own buffer).
#pragma once
#include <vector>

#include "core/scene.h"
#include "raster/delta_form_factors.h"
#include "raster/item_buffer.h"

namespace ff {

// F(dA at point, normal -> visible part of patch k) for every patch k, as the item buffer sees it
// (see renderItemBufferCpu for point, normal and skipPatch). Uses cachedTable(layout, rule).
std::vector<double> itemBufferRow(const Scene& scene, const Vec3& point, const Vec3& normal,
                                  const ItemBufferLayout& layout, DeltaRule rule, int skipPatch = -1);

}  // namespace ff
