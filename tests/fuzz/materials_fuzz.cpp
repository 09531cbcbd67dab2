// libFuzzer target for the materials reader (render/materials.h), against the surfaces of the Cornell
// box's render mesh (floor, ceiling, back, left, right and the light cut out of the ceiling): it sets
// materials a light solve can take, or throws InputError.
#include <cmath>

#include "core/builtin_scenes.h"
#include "fuzz/fuzz_support.h"
#include "render/materials.h"
#include "render/preset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const ff::Scene room = ff::makeBuiltinScene("builtin:cornell?n=1");
    static const ff::RenderPreset preset = ff::renderPreset(room);
    static const ff::Scene mesh = ff::refineScene(room, 0.0, preset.cutouts);
    const std::string_view bytes = ff::fuzz::bytesOf(data, size);
    ff::fuzz::readOrInputError([&] {
        ff::Materials m = ff::presetMaterials(preset, mesh);
        ff::applyMaterials(m, bytes, "fuzz.csv", mesh);
        FF_CHECK(m.surfaces.size(), ==, mesh.surfaces.size());
        for (const ff::Material& material : m.surfaces)
            for (int c = 0; c < 3; ++c) {
                FF_CHECK(material.reflectance[c] >= 0.0 && material.reflectance[c] < 1.0, ==, true);
                FF_CHECK(std::isfinite(material.emission[c]) && material.emission[c] >= 0.0, ==, true);
            }
    });
    return 0;
}
