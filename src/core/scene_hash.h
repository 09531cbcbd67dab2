// A stable fingerprint of a scene's geometry, so that an item-buffer dump can tell whether it was
// rendered from the scene it is reduced against (`formfactor reduce FILE.exr SCENE`).
#pragma once
#include <cstdint>
#include <string>

#include "core/matrix.h"
#include "core/scene.h"

namespace ff {

// FNV-1a (64 bit) over the little-endian bytes of: the patch count; the scene's origin; for each patch in
// order its vertex count and its vertices' coordinates (relative to the origin, as the scene stores them;
// -0 counted as +0). Independent of the source's name, surface labels and process: the same file or
// builtin spec always gives the same value, and moving, adding or reordering a vertex changes it.
uint64_t sceneHash(const Scene& scene);
// "fnv1a64:" and 16 lower-case hex digits.
std::string sceneHashString(const Scene& scene);

// FNV-1a (64 bit) over the matrix's size and its entries' exact bits, row by row (-0 and +0 differ):
// equal strings mean bit-identical matrices. "fnv1a64:" and 16 lower-case hex digits.
std::string matrixHashString(const Matrix& f);

}  // namespace ff
