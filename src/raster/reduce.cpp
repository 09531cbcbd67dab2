// Item-buffer reduction. Neighbouring pixels mostly see the same patch, so the loop walks runs of
// equal IDs: inside a run it only compares IDs and adds weights into a register, and row[id] is loaded,
// range-checked and stored once per run. The additions happen in the same order as a pixel-by-pixel
// loop, so the result is bit-identical to it (no reassociation, no partial sums).
#include "raster/reduce.h"

#include "core/error.h"

namespace ff {

double reduceItemBuffer(std::span<const uint32_t> ids, const DeltaFormFactorTable& table, std::span<double> row) {
    FF_CHECK(ids.size(), ==, table.weights.size());
    const uint32_t* id = ids.data();
    const double* weight = table.weights.data();
    const size_t n = ids.size();
    const size_t rowSize = row.size();
    double covered = 0.0;
    size_t i = 0;
    while (i < n) {
        const uint32_t current = id[i];
        if (current == kNoPatch || current == kBackFace) {
            ++i;
            while (i < n && id[i] == current) ++i;
            continue;
        }
        FF_CHECK(static_cast<size_t>(current), <, rowSize);
        double acc = row[current];
        do {
            acc += weight[i];
            covered += weight[i];
            ++i;
        } while (i < n && id[i] == current);
        row[current] = acc;
    }
    return covered;
}

}  // namespace ff
