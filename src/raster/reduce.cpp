// Item-buffer reduction. Neighbouring pixels mostly see the same patch, so the loop walks runs of equal
// IDs within each atlas row and adds one prefix-sum difference per run: the inner loop only compares
// IDs, and row[id] is loaded, range-checked and stored once per run.
#include "raster/reduce.h"

#include "core/error.h"

namespace ff {

double reduceItemBuffer(std::span<const uint32_t> ids, const DeltaFormFactorTable& table, std::span<double> row) {
    FF_CHECK(ids.size(), ==, table.weights.size());
    const size_t width = static_cast<size_t>(table.layout.width);
    const size_t height = static_cast<size_t>(table.layout.height);
    FF_CHECK(table.rowPrefix.size(), ==, (width + 1) * height);
    const size_t rowSize = row.size();
    double covered = 0.0;
    for (size_t y = 0; y < height; ++y) {
        const uint32_t* id = ids.data() + y * width;
        const double* prefix = table.rowPrefix.data() + y * (width + 1);
        size_t x = 0;
        double rowCovered = 0.0;
        while (x < width) {
            const uint32_t current = id[x];
            const size_t start = x;
            ++x;
            // Blocks of 8 with no early exit inside vectorise; the scalar loop finds the run's end.
            while (x + 8 <= width) {
                uint32_t differ = 0;
                for (size_t k = 0; k < 8; ++k) differ |= id[x + k] ^ current;
                if (differ) break;
                x += 8;
            }
            while (x < width && id[x] == current) ++x;
            if (current == kNoPatch || current == kBackFace) continue;
            FF_CHECK(static_cast<size_t>(current), <, rowSize);
            const double w = prefix[x] - prefix[start];
            row[current] += w;
            rowCovered += w;
        }
        covered += rowCovered;
    }
    return covered;
}

double reduceItemBufferPixelByPixel(std::span<const uint32_t> ids, const DeltaFormFactorTable& table,
                                    std::span<double> row) {
    FF_CHECK(ids.size(), ==, table.weights.size());
    double covered = 0.0;
    for (size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] == kNoPatch || ids[i] == kBackFace) continue;
        FF_CHECK(static_cast<size_t>(ids[i]), <, row.size());
        row[ids[i]] += table.weights[i];
        covered += table.weights[i];
    }
    return covered;
}

}  // namespace ff
