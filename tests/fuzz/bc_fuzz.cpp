// libFuzzer target for the boundary conditions reader (solve/boundary_conditions.h), against the
// surfaces of builtin:cube?box=0.3 (x0 .. z1 and box): it returns conditions that a solve can take, or
// throws InputError.
#include "core/builtin_scenes.h"
#include "fuzz/fuzz_support.h"
#include "solve/boundary_conditions.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const ff::Scene scene = ff::makeBuiltinScene("builtin:cube?box=0.3");
    const std::string_view bytes = ff::fuzz::bytesOf(data, size);
    ff::fuzz::readOrInputError([&] {
        const ff::BoundaryConditions bc = ff::parseBoundaryConditions(bytes, "fuzz.csv", scene);
        FF_CHECK(bc.surfaces.size(), ==, scene.surfaces.size());
        for (const ff::SurfaceCondition& c : bc.surfaces) {
            FF_CHECK(c.line, >, 0);  // every surface of the cube exchanges radiation: all are listed
            FF_CHECK(c.emissivity > 0.0 && c.emissivity <= 1.0, ==, true);
            if (c.temperatureGiven) {
                FF_CHECK(std::isfinite(c.temperature) && c.temperature >= 0.0, ==, true);
            } else {
                FF_CHECK(std::isfinite(c.flux), ==, true);
            }
        }
    });
    return 0;
}
