// Reduction of an item buffer to one row of form factors: F(dA -> patch k) = Σ weights of the pixels
// whose ID is k.
#pragma once
#include <cstdint>
#include <span>

#include "raster/delta_form_factors.h"

namespace ff {

// ids: one per pixel, laid out as table.layout (width × height, row 0 at the bottom). Adds the weight of
// every run of equal IDs within an atlas row to row[id] as a difference of the table's row prefix sums
// (one add per run, not per pixel: the weights are never read); kNoPatch and kBackFace pixels are
// skipped, any other id must be < row.size(). Returns the summed weight of the pixels that hit a patch.
// Each run's weight carries the rounding of its prefix values (<= 2^-53 of the row's partial sum).
double reduceItemBuffer(std::span<const uint32_t> ids, const DeltaFormFactorTable& table, std::span<double> row);

// The same sum pixel by pixel in scan order (the reference the fast path is tested against).
double reduceItemBufferPixelByPixel(std::span<const uint32_t> ids, const DeltaFormFactorTable& table,
                                    std::span<double> row);

}  // namespace ff
