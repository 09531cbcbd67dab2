// Reduction of an item buffer to one row of form factors: F(dA -> patch k) = Σ weights of the pixels
// whose ID is k.
#pragma once
#include <cstdint>
#include <span>

#include "raster/delta_form_factors.h"

namespace ff {

// ids: one per pixel, laid out as table.layout (width × height, row 0 at the bottom). Adds each pixel's
// weight to row[id] in scan order, in double (bit-identical to adding pixel by pixel); kNoPatch and
// kBackFace pixels are skipped, any other id must be < row.size(). Returns the summed weight of the
// pixels that hit a patch (also in scan order).
double reduceItemBuffer(std::span<const uint32_t> ids, const DeltaFormFactorTable& table, std::span<double> row);

}  // namespace ff
