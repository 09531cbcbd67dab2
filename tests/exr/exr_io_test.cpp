// Item-buffer dumps as OpenEXR without GL: round trips of synthetic dumps, the reduction from a dump,
// and a negative test for every way a path or a file can be wrong.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "exr/item_buffer_exr.h"
#include "exr/minimal_exr.h"
#include "raster/reduce.h"
#include "support/test_support.h"

namespace ff {
namespace {

// A dump with every kind of pixel: runs of patch IDs, nothing, back faces; depths finite and +inf.
ItemBufferDump syntheticDump(const ItemBufferLayout& layout, DeltaRule rule, uint64_t seed) {
    ItemBufferDump d;
    d.layout = layout;
    d.rule = rule;
    d.patchCount = 17;
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<uint32_t> pick(0, 18);
    std::uniform_real_distribution<float> distance(0.01f, 5.0f);
    const size_t pixels = size_t(layout.width) * size_t(layout.height);
    while (d.ids.size() < pixels) {
        uint32_t id = pick(rng);
        id = id == 17 ? kNoPatch : id == 18 ? kBackFace : id;
        for (size_t k = 0, run = 1 + rng() % 9; k < run && d.ids.size() < pixels; ++k) {
            d.ids.push_back(id);
            d.depth.push_back(id == kNoPatch ? std::numeric_limits<float>::infinity() : distance(rng));
        }
    }
    d.point = {0.1, 1e6 + 0.25, -3.0 / 7.0};
    d.normal = glm::normalize(Vec3{1, 2, 3});
    d.eyeOffset = 1.7e-6;
    d.backend = "synthetic";
    d.renderer = "none";
    d.sceneSource = "builtin:cube?n=2&scale=3";
    d.sceneHash = "fnv1a64:0123456789abcdef";
    d.receiverIndex = 42;
    return d;
}

void expectEqualDumps(const ItemBufferDump& a, const ItemBufferDump& b) {
    EXPECT_EQ(a.layout.method, b.layout.method);
    EXPECT_EQ(a.layout.resolution, b.layout.resolution);
    EXPECT_EQ(a.layout.planeHalfWidth, b.layout.planeHalfWidth);
    EXPECT_EQ(a.layout.width, b.layout.width);
    EXPECT_EQ(a.layout.height, b.layout.height);
    EXPECT_EQ(a.rule, b.rule);
    EXPECT_EQ(a.ids, b.ids);
    ASSERT_EQ(a.depth.size(), b.depth.size());
    for (size_t k = 0; k < a.depth.size(); ++k)
        ASSERT_EQ(std::bit_cast<uint32_t>(a.depth[k]), std::bit_cast<uint32_t>(b.depth[k])) << k;
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.eyeOffset, b.eyeOffset);
    EXPECT_EQ(a.backend, b.backend);
    EXPECT_EQ(a.renderer, b.renderer);
    EXPECT_EQ(a.sceneSource, b.sceneSource);
    EXPECT_EQ(a.sceneHash, b.sceneHash);
    EXPECT_EQ(a.patchCount, b.patchCount);
    EXPECT_EQ(a.receiverIndex, b.receiverIndex);
}

class ExrDump : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-exr"); }
    void TearDown() override {
        std::filesystem::permissions(dir_, std::filesystem::perms::owner_all);
        std::filesystem::remove_all(dir_);
    }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

// The error a call raises: the path it names and its message.
std::string errorOf(const std::function<void()>& f) {
    return test::inputErrorOf(f);
}

TEST_F(ExrDump, RoundTripsEveryFieldBitForBit) {
    const ItemBufferDump cases[] = {syntheticDump(ItemBufferLayout::hemicube(16), DeltaRule::Exact, 1),
                                    syntheticDump(ItemBufferLayout::plane(12, 2.5), DeltaRule::CentrePoint, 2),
                                    syntheticDump(ItemBufferLayout::hemicube(2), DeltaRule::CentrePoint, 3)};
    for (const ItemBufferDump& d : cases) {
        const std::string file = path("d.exr");
        writeItemBufferExr(file, d);
        expectEqualDumps(readItemBufferExr(file), d);
        // No temporary file is left beside it.
        EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), 1);
        // The dff channel holds the table's weights as float, in the same (bottom-up) order as the IDs.
        const std::vector<float> dff = readItemBufferDffChannel(file);
        const DeltaFormFactorTable& table = cachedTable(d.layout, d.rule);
        ASSERT_EQ(dff.size(), table.weights.size());
        for (size_t k = 0; k < dff.size(); ++k) ASSERT_EQ(dff[k], float(table.weights[k])) << k;
    }
}

// The row from a dump is reduceItemBuffer on its IDs with cachedTable(layout, rule): bit-identical.
TEST_F(ExrDump, ReducesToTheSameRowAsTheItemBuffer) {
    const ItemBufferDump d = syntheticDump(ItemBufferLayout::hemicube(32), DeltaRule::Exact, 4);
    writeItemBufferExr(path("d.exr"), d);
    const std::vector<double> fromFile = reduceItemBufferDump(readItemBufferExr(path("d.exr")));
    std::vector<double> direct(d.patchCount, 0.0);
    reduceItemBuffer(d.ids, cachedTable(d.layout, d.rule), direct);
    ASSERT_EQ(fromFile.size(), 17u);
    for (size_t k = 0; k < direct.size(); ++k)
        EXPECT_EQ(std::bit_cast<uint64_t>(fromFile[k]), std::bit_cast<uint64_t>(direct[k])) << k;
}

TEST_F(ExrDump, PreviewColoursSeparateReservedIds) {
    EXPECT_EQ(itemBufferPreviewColour(kNoPatch), (std::array<float, 3>{0, 0, 0}));
    const auto grey = itemBufferPreviewColour(kBackFace);
    EXPECT_EQ(grey[0], grey[1]);
    EXPECT_EQ(grey[1], grey[2]);
    for (uint32_t id = 0; id < 1000; ++id) {
        const auto c = itemBufferPreviewColour(id);
        EXPECT_GT(c[0] + c[1] + c[2], 3 * grey[0]) << id;  // a patch is brighter than a back face
        EXPECT_NE(c, itemBufferPreviewColour(id + 1)) << id;
    }
}

// The minimal writer's files are valid EXR for the standard tools too, so "foreign" below is foreign.
TEST_F(ExrDump, MinimalWriterMakesValidExr) {
    test::writeMinimalExr(path("y.exr"), 3, 2, {{"Y", 2, {0, 0, 0, 0, 0, 0}}});
    if (!std::filesystem::exists("/usr/bin/exrheader")) GTEST_SKIP() << "exrheader not installed (package openexr)";
    const auto r = test::runCommand("/usr/bin/exrheader " + path("y.exr"));
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("Y, 32-bit floating-point"), std::string::npos) << r.out;
}

struct BadFile {
    std::string name, message;
};

TEST_F(ExrDump, RejectsBadFilesNamingPathAndProblem) {
    const ItemBufferDump good = syntheticDump(ItemBufferLayout::hemicube(8), DeltaRule::Exact, 5);
    writeItemBufferExr(path("good.exr"), good);
    const auto size = std::filesystem::file_size(path("good.exr"));
    std::filesystem::copy_file(path("good.exr"), path("truncated.exr"));
    std::filesystem::resize_file(path("truncated.exr"), size * 2 / 3);
    std::filesystem::copy_file(path("good.exr"), path("header-only.exr"));
    std::filesystem::resize_file(path("header-only.exr"), 200);
    {
        std::string bytes(size, '\0');
        std::ifstream(path("good.exr"), std::ios::binary).read(bytes.data(), std::streamsize(size));
        for (size_t k = size / 2; k < size / 2 + 16; ++k) bytes[k] = char(bytes[k] ^ 0x5a);  // inside the zlib data
        std::ofstream(path("flipped.exr"), std::ios::binary) << bytes;
    }
    std::ofstream(path("text.exr")) << "v 0 0 0\n";
    std::ofstream(path("empty.exr"));
    test::writeMinimalExr(path("foreign.exr"), 2, 2, {{"Y", 2, {0, 0, 0, 0}}});
    // Our channels, right sizes, but not written by formfactor (no attributes).
    test::writeMinimalExr(path("no-attributes.exr"), 8, 24,
                          {{"depth", 2, std::vector<uint32_t>(192)}, {"id", 0, std::vector<uint32_t>(192)}});
    std::filesystem::create_directory(path("folder.exr"));
    const BadFile cases[] = {
        {"missing.exr", "cannot read: no such file"},
        {"folder.exr", "it is a directory"},
        {"text.exr", "not an OpenEXR file"},
        {"empty.exr", "not an OpenEXR file"},
        {"truncated.exr", "corrupt or truncated OpenEXR file"},
        {"header-only.exr", "corrupt or truncated OpenEXR file"},
        {"flipped.exr",
         "corrupt or truncated OpenEXR file: Error reading pixel data from image file. Data decompression"},
        {"foreign.exr", "foreign OpenEXR file: no ffFormat attribute"},
        {"no-attributes.exr", "foreign OpenEXR file"},
    };
    for (const BadFile& c : cases) {
        const std::string message = errorOf([&] { readItemBufferExr(path(c.name)); });
        EXPECT_EQ(message.rfind(path(c.name) + ": ", 0), 0u) << message;
        EXPECT_NE(message.find(c.message), std::string::npos) << c.name << ": " << message;
    }
}

// A good dump's bytes with the int32 fields at `offset` bytes after `key` replaced.
std::string patchedDump(const std::string& file, const std::string& key, size_t offset,
                        const std::vector<int32_t>& values) {
    std::ifstream in(file, std::ios::binary);
    std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const size_t at = bytes.find(key);
    if (at == std::string::npos) throw std::runtime_error("no " + key + " in " + file);
    for (size_t k = 0; k < values.size(); ++k)
        std::memcpy(bytes.data() + at + key.size() + offset + 4 * k, &values[k], 4);  // little-endian host
    return bytes;
}

// Found by fuzzing (tests/fuzz/exr_fuzz.cpp): OpenEXR's C++ reader allocated, and zeroed, what a string
// attribute's size claimed before reading it: a 1.5 kB dump took 11 s and 2 GB (exrheader, the same
// library, still does).
TEST_F(ExrDump, FuzzAttributeSizeBeyondTheFileIsRefusedBeforeAllocating) {
    writeItemBufferExr(path("good.exr"), syntheticDump(ItemBufferLayout::hemicube(2), DeltaRule::Exact, 7));
    const std::string key("ffBackend\0string\0", 17);
    const std::string bytes = patchedDump(path("good.exr"), key, 0, {2000000000});
    EXPECT_EQ(errorOf([&] { parseItemBufferExr(bytes, "big-attribute.exr"); }),
              "big-attribute.exr: corrupt or truncated OpenEXR file: Attribute 'ffBackend', type 'string': "
              "Invalid size 2000000000");
}

// The same header check bounds the data window by the largest dump (hemicube N=4096: 4096 x 12288).
TEST_F(ExrDump, DataWindowBeyondTheLargestDumpIsRefusedByTheHeaderCheck) {
    writeItemBufferExr(path("good.exr"), syntheticDump(ItemBufferLayout::hemicube(2), DeltaRule::Exact, 8));
    const std::string key("dataWindow\0box2i\0", 17);
    const std::string bytes = patchedDump(path("good.exr"), key, 4, {0, 0, 1, 100000000});
    EXPECT_EQ(errorOf([&] { parseItemBufferExr(bytes, "tall.exr"); }),
              "tall.exr: corrupt or truncated OpenEXR file: Invalid height (100000001) too large (max 12288)");
}

TEST_F(ExrDump, RejectsInconsistentDumps) {
    ItemBufferDump d = syntheticDump(ItemBufferLayout::hemicube(8), DeltaRule::Exact, 6);
    d.ids[5] = 17;  // == patchCount
    EXPECT_NE(errorOf([&] { writeItemBufferExr(path("bad.exr"), d); }).find("holds patch ID 17 but the scene has 17"),
              std::string::npos);
    d.ids.pop_back();
    EXPECT_NE(errorOf([&] { writeItemBufferExr(path("bad.exr"), d); }).find("inconsistent item buffer"),
              std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(path("bad.exr")));
}

TEST_F(ExrDump, UnwritablePathsAreErrorsAndLeaveNothing) {
    const ItemBufferDump d = syntheticDump(ItemBufferLayout::plane(8, 1.0), DeltaRule::Exact, 7);
    for (const std::string& bad :
         {std::string("/proc/ff-test.exr"), std::string("/dev/null/ff.exr"), path("no/such/dir/d.exr")}) {
        const std::string message = errorOf([&] { writeItemBufferExr(bad, d); });
        EXPECT_EQ(message.rfind(bad + ": cannot write", 0), 0u) << message;
    }
    EXPECT_NE(errorOf([&] { writeItemBufferExr(path("d.png"), d); }).find("must end in .exr"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(path("d.png")));
    // Dump directories: created when missing, refused when they cannot be written.
    prepareDumpDirectory(path("new/nested"));
    EXPECT_TRUE(std::filesystem::is_directory(path("new/nested")));
    EXPECT_TRUE(std::filesystem::is_empty(path("new/nested")));
    EXPECT_NE(errorOf([] { prepareDumpDirectory("/proc/ff-dumps"); }).find("/proc/ff-dumps: cannot create"),
              std::string::npos);
    std::ofstream(path("plain-file"));
    EXPECT_NE(errorOf([&] { prepareDumpDirectory(path("plain-file")); }).find(path("plain-file")), std::string::npos);
    EXPECT_EQ(receiverDumpPath("out", 12), "out/receiver-000012.exr");
}

}  // namespace
}  // namespace ff
