// libFuzzer target for the View3D .vs3 reader (io/vs3_reader.h).
#include <sstream>

#include "fuzz/fuzz_support.h"
#include "io/vs3_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(ff::fuzz::bytesOf(data, size));
    ff::ReadOptions options;
    options.strictPlanarity = size > 0 && (data[0] & 1) != 0;
    ff::fuzz::readOrInputError([&] {
        std::istringstream in(text);
        const ff::Vs3Model model = ff::parseVs3(in, "fuzz.vs3", options);
        ff::fuzz::checkScene(model.scene);
        FF_CHECK(model.surfaces.size(), ==, model.scene.patches.size());
        FF_CHECK(model.vertices.size(), ==, model.scene.vertices.size());
    });
    return 0;
}
