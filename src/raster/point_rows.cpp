#include "raster/point_rows.h"

#include "raster/cpu_reference.h"
#include "raster/reduce.h"

namespace ff {

std::vector<double> itemBufferRow(const Scene& scene, const Vec3& point, const Vec3& normal,
                                  const ItemBufferLayout& layout, DeltaRule rule, int skipPatch) {
    const std::vector<uint32_t> ids = renderItemBufferCpu(scene, point, normal, layout, skipPatch);
    std::vector<double> row(scene.patches.size(), 0.0);
    reduceItemBuffer(ids, cachedTable(layout, rule), row);
    return row;
}

}  // namespace ff
