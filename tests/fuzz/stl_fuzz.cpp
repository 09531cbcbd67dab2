// libFuzzer target for the STL reader (io/stl_reader.h), ASCII and binary alike.
#include "fuzz/fuzz_support.h"
#include "io/stl_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes = ff::fuzz::bytesOf(data, size);
    ff::fuzz::readOrInputError([&] { ff::fuzz::checkScene(ff::parseStl(bytes, "fuzz.stl")); });
    return 0;
}
