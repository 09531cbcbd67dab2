// libFuzzer target for the item-buffer dump reader (exr/item_buffer_exr.h), from memory. OpenEXR
// itself is Debian's build, not instrumented: ASan sees its heap through malloc, not its reads.
#include "fuzz/fuzz_support.h"
#include "exr/item_buffer_exr.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string bytes(ff::fuzz::bytesOf(data, size));
    ff::fuzz::readOrInputError([&] {
        const ff::ItemBufferDump dump = ff::parseItemBufferExr(bytes, "fuzz.exr");
        const size_t pixels = size_t(dump.layout.width) * size_t(dump.layout.height);
        FF_CHECK(dump.ids.size(), ==, pixels);
        FF_CHECK(dump.depth.size(), ==, pixels);
    });
    return 0;
}
