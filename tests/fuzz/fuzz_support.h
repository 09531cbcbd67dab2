// What every fuzz target holds a reader to: it returns a scene whose patches are well formed, or it
// throws InputError. Any other exception escapes LLVMFuzzerTestOneInput and aborts, a broken scene
// fails an FF_CHECK, and libFuzzer reports both as crashes (as it does ASan and UBSan reports and hangs).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/scene.h"

namespace ff::fuzz {

inline std::string_view bytesOf(const uint8_t* data, size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

// Invariants a reader's scene meets whatever the input was: at least one patch, every patch a polygon
// of finite positive area whose ids index the scene's vertices and whose surface indexes its labels.
inline void checkScene(const Scene& scene) {
    FF_CHECK(scene.patches.size(), >, size_t(0));
    for (const Patch& p : scene.patches) {
        FF_CHECK(p.vertices.size(), >=, size_t(3));
        FF_CHECK(p.vertexIds.size(), ==, p.vertices.size());
        for (const int id : p.vertexIds) {
            FF_CHECK(id, >=, 0);
            FF_CHECK(size_t(id), <, scene.vertices.size());
        }
        FF_CHECK(p.surface, >=, 0);
        FF_CHECK(size_t(p.surface), <, scene.surfaces.size());
        FF_CHECK(std::isfinite(p.area), ==, true);
        FF_CHECK(p.area, >, 0.0);
    }
}

// Runs read(), which checks what the reader returned; InputError is the one accepted failure.
template <class Read>
void readOrInputError(Read&& read) {
    try {
        read();
    } catch (const InputError&) {
    }
}

}  // namespace ff::fuzz
