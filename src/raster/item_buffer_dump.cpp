#include "raster/item_buffer_dump.h"

#include "core/error.h"
#include "raster/reduce.h"

namespace ff {

const char* projectionMethodName(ProjectionMethod method) {
    return method == ProjectionMethod::Hemicube ? "hemicube" : "plane";
}

const char* deltaRuleName(DeltaRule rule) {
    return rule == DeltaRule::Exact ? "exact" : "centre";
}

void checkItemBufferDump(const ItemBufferDump& dump, const std::string& where) {
    const size_t pixels = size_t(dump.layout.width) * size_t(dump.layout.height);
    if (pixels == 0 || dump.ids.size() != pixels || dump.depth.size() != pixels) {
        throw InputError(where, 0,
                         "inconsistent item buffer: " + std::to_string(dump.ids.size()) + " IDs and " +
                             std::to_string(dump.depth.size()) + " depths for the " +
                             std::to_string(dump.layout.width) + "x" + std::to_string(dump.layout.height) + " layout");
    }
    for (size_t k = 0; k < pixels; ++k) {
        const uint32_t id = dump.ids[k];
        if (id != kNoPatch && id != kBackFace && id >= dump.patchCount) {
            throw InputError(where, 0,
                             "inconsistent item buffer: pixel x=" + std::to_string(k % size_t(dump.layout.width)) +
                                 " y=" + std::to_string(k / size_t(dump.layout.width)) +
                                 " (from the bottom) holds patch ID " + std::to_string(id) + " but the scene has " +
                                 std::to_string(dump.patchCount) + " patches");
        }
    }
}

std::vector<double> reduceItemBufferDump(const ItemBufferDump& dump) {
    checkItemBufferDump(dump, "item buffer");
    std::vector<double> row(dump.patchCount, 0.0);
    reduceItemBuffer(dump.ids, cachedTable(dump.layout, dump.rule), row);
    return row;
}

}  // namespace ff
