// libFuzzer target for the OBJ reader (io/obj_reader.h), with and without strict planarity.
#include <sstream>

#include "fuzz/fuzz_support.h"
#include "io/obj_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(ff::fuzz::bytesOf(data, size));
    // The first byte picks the option, so the corpus explores both.
    ff::ReadOptions options;
    options.strictPlanarity = size > 0 && (data[0] & 1) != 0;
    ff::fuzz::readOrInputError([&] {
        std::istringstream in(text);
        ff::fuzz::checkScene(ff::parseObj(in, "fuzz.obj", options));
    });
    return 0;
}
