// Golden item buffers: the rasterizer pinned down by expected dumps under tests/exr/expected/ (Embree's
// primID image tests). IDs compare exactly except for a stated number of edge pixels (a pixel whose
// 4-neighbourhood holds another ID: the only place a rasterizer's tie rules may differ), weights and
// rows within stated thresholds. On failure the actual dump and a difference image (red where the
// IDs differ) land in <build>/golden-failures/. The references change only when FF_UPDATE_GOLDEN=1
// (README, "Golden item buffers"); nothing else writes them.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "core/scene_hash.h"
#include "exr/item_buffer_exr.h"
#include "raster/cpu_reference.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#include "raster_gl/gl_support.h"
#endif

namespace ff {
namespace {

struct GoldenCase {
    std::string name, scene;
    Vec3 at, normal;  // absolute; the normal unit
    ProjectionMethod method;
    int resolution;
    double planeHalfWidth;
    size_t maxCpuEdgeMismatches;  // the CPU pixel-centre ray caster against the reference (measured, below)
};

void PrintTo(const GoldenCase& c, std::ostream* os) {
    *os << c.name;
}

// Stated edge-pixel allowances. GL: Mesa llvmpipe must reproduce the references exactly (measured on
// Mesa 22.3.6: 0 differing pixels for EGL surfaceless and for OSMesa in every case; the references were
// written through EGL); another rasterizer may resolve ties on edges its own way, for at most 0.2 % of
// the pixels (and at least 4). The CPU ray caster (ties broken by its own rule) measured 16 of 3072
// (cube: the pixel centres on the four diagonals where the walls' corners project in the top face are
// exact ties; 32 such centres lie outside the ceiling, so at most 32 can differ), 2 of 6912 and 1 of 1024.
[[maybe_unused]] size_t glEdgeAllowance(const std::string& renderer, size_t pixels) {
    if (renderer.rfind("llvmpipe", 0) == 0) return 0;
    return std::max<size_t>(4, pixels / 500);
}

std::vector<GoldenCase> goldenCases() {
    return {
        // From the floor centre the ceiling's edges fall on pixel boundaries; the walls' corners on diagonals.
        {"cube_floor_centre_hemicube32",
         "builtin:cube",
         {0.5, 0.5, 0.0},
         {0, 0, 1},
         ProjectionMethod::Hemicube,
         32,
         0,
         32},
        // Near the ceiling corner looking down the diagonal: both blocks, the open front, edges at all angles.
        {"cornell_blocks_corner_hemicube48",
         "builtin:cornell?blocks=1",
         {0.9, 0.85, 0.95},
         glm::normalize(Vec3{-1, -1, -1}),
         ProjectionMethod::Hemicube,
         48,
         0,
         12},
        // On the left wall, tilted toward the back: a plane of half-width 3 sees 52 of the 90 patches.
        {"cornell_blocks_wall_plane32",
         "builtin:cornell?blocks=1",
         {0.0, 0.3, 0.5},
         glm::normalize(Vec3{1, 0.2, 0}),
         ProjectionMethod::Plane,
         32,
         3.0,
         4},
    };
}

std::string expectedPath(const GoldenCase& c) {
    return std::string(FF_SOURCE_DIR) + "/tests/exr/expected/" + c.name + ".exr";
}

bool updating() {
    const char* v = std::getenv("FF_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

[[maybe_unused]] ItemBufferLayout layoutOf(const GoldenCase& c) {
    return c.method == ProjectionMethod::Hemicube ? ItemBufferLayout::hemicube(c.resolution)
                                                  : ItemBufferLayout::plane(c.resolution, c.planeHalfWidth);
}

// Pixels whose IDs differ, and those of them that are not on an edge (no 4-neighbour, in either buffer,
// with another ID): an interior mismatch is a hole or a wrong patch, never a tie.
struct IdComparison {
    size_t mismatches = 0, interior = 0;
};

IdComparison compareIds(const ItemBufferLayout& layout, const std::vector<uint32_t>& expected,
                        const std::vector<uint32_t>& actual) {
    IdComparison r;
    const int w = layout.width, h = layout.height;
    const auto at = [&](const std::vector<uint32_t>& ids, int x, int y) {
        return ids[size_t(y) * size_t(w) + size_t(x)];
    };
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (at(expected, x, y) == at(actual, x, y)) continue;
            ++r.mismatches;
            bool edge = false;
            for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                const int u = x + dx, v = y + dy;
                if (u < 0 || v < 0 || u >= w || v >= h) continue;
                edge = edge || at(expected, u, v) != at(expected, x, y) || at(actual, u, v) != at(actual, x, y);
            }
            r.interior += !edge;
        }
    }
    return r;
}

void writeFailure(const std::string& name, const ItemBufferDump& expected, const ItemBufferDump& actual) {
    const std::string dir = std::string(FF_BUILD_DIR) + "/golden-failures";
    std::filesystem::create_directories(dir);
    writeItemBufferExr(dir + "/" + name + ".actual.exr", actual);
    writeItemBufferDiffExr(dir + "/" + name + ".diff.exr", expected, actual);
    ADD_FAILURE() << "golden mismatch: wrote " << dir << "/" << name << ".actual.exr and .diff.exr (red: IDs differ); "
                  << "if the change is intended, regenerate with FF_UPDATE_GOLDEN=1 (README, Golden item buffers)";
}

// The reference, after checking that it describes this case (a stale file fails here, not later).
ItemBufferDump loadExpected(const GoldenCase& c, const Scene& scene) {
    const ItemBufferDump e = readItemBufferExr(expectedPath(c));
    EXPECT_EQ(e.layout.method, c.method);
    EXPECT_EQ(e.layout.resolution, c.resolution);
    EXPECT_EQ(e.layout.planeHalfWidth, c.method == ProjectionMethod::Plane ? c.planeHalfWidth : 0.0);
    EXPECT_EQ(e.rule, DeltaRule::Exact);
    // The stored point is the one rendered from: c.at, or c.at nudged off the patch whose edge it lies on
    // (core/eye_placement.h: at most kMaxNudge of that patch's radius, here < 1e-3 of the room).
    EXPECT_LE(length(e.point - c.at), 1e-3) << "the reference was rendered from another point";
    EXPECT_EQ(e.normal, c.normal);
    EXPECT_EQ(e.patchCount, scene.patches.size());
    EXPECT_EQ(e.sceneHash, sceneHashString(scene)) << "the scene " << c.scene << " changed since the reference";
    return e;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

// GL-free: the stored weights are today's table (float of the exact double weights), and the CPU ray
// caster from the stored eye sees what the reference saw, but for pixel-centre ties on edges.
TEST_P(Golden, ReferenceAgreesWithTableAndCpuRayCaster) {
    const GoldenCase& c = GetParam();
    if (updating()) GTEST_SKIP() << "FF_UPDATE_GOLDEN=1: the GL cases write the references";
    const Scene scene = makeBuiltinScene(c.scene);
    ASSERT_TRUE(std::filesystem::exists(expectedPath(c)))
        << expectedPath(c) << " is missing: generate it with FF_UPDATE_GOLDEN=1 (README, Golden item buffers)";
    const ItemBufferDump e = loadExpected(c, scene);
    const std::vector<float> dff = readItemBufferDffChannel(expectedPath(c));
    const DeltaFormFactorTable& table = cachedTable(e.layout, e.rule);
    ASSERT_EQ(dff.size(), table.weights.size());
    size_t changed = 0;
    for (size_t k = 0; k < dff.size(); ++k)
        changed += std::abs(double(dff[k]) - table.weights[k]) > 1e-7 * table.weights[k];
    EXPECT_EQ(changed, 0u) << "delta form factors differ from the reference's by more than 1e-7 relative";

    ItemBufferDump cpu = e;
    const Vec3 p = e.point - scene.origin;
    cpu.ids = renderItemBufferCpu(scene, p + e.eyeOffset * c.normal, c.normal, e.layout);
    cpu.backend = "cpu-reference";
    const IdComparison ids = compareIds(e.layout, e.ids, cpu.ids);
    std::printf("[ golden   ] %s: CPU ray caster vs reference: %zu of %zu pixels differ (%zu interior)\n",
                c.name.c_str(), ids.mismatches, e.ids.size(), ids.interior);
    EXPECT_EQ(ids.interior, 0u);
    EXPECT_LE(ids.mismatches, c.maxCpuEdgeMismatches);
    if (ids.interior > 0 || ids.mismatches > c.maxCpuEdgeMismatches) writeFailure(c.name + "_cpu", e, cpu);
}

#ifdef FF_WITH_GL
}  // namespace
// For test names and messages (found by argument-dependent lookup, so in ff itself).
void PrintTo(GlBackend b, std::ostream* os) {
    *os << test::backendName(b);
}
namespace {

class GoldenGl : public ::testing::TestWithParam<std::tuple<GoldenCase, GlBackend>> {};

TEST_P(GoldenGl, MatchesReference) {
    const auto& [c, backend] = GetParam();
    FF_GL_CONTEXT_OR_SKIP(ctx, backend);
    if (updating() && backend != GlBackend::Egl)
        GTEST_SKIP() << "FF_UPDATE_GOLDEN=1: the EGL case writes the reference";
    const Scene scene = makeBuiltinScene(c.scene);
    ProjectionOptions o;
    o.method = c.method;
    o.resolution = c.resolution;
    o.planeHalfWidth = c.method == ProjectionMethod::Plane ? c.planeHalfWidth : 10.0;
    o.backend = backend;
    ProjectionRowEstimator estimator(scene, o);
    ItemBufferDump actual;
    estimator.setDumpSink({}, [&](ItemBufferDump& d) {
        // d.point: the point rendered from (c.at, or nudged off a patch it lies on), absolute.
        d.receiverIndex = -1;
        actual = std::move(d);
    });
    std::vector<double> row(scene.patches.size(), 0.0);
    estimator.addRow(c.at - scene.origin, c.normal, row);
    ASSERT_EQ(actual.ids.size(), size_t(layoutOf(c).width) * size_t(layoutOf(c).height));

    if (updating()) {
        std::filesystem::create_directories(std::filesystem::path(expectedPath(c)).parent_path());
        writeItemBufferExr(expectedPath(c), actual);
        std::printf("[ golden   ] updated %s (%ju bytes)\n", expectedPath(c).c_str(),
                    uintmax_t(std::filesystem::file_size(expectedPath(c))));
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(expectedPath(c)))
        << expectedPath(c) << " is missing: generate it with FF_UPDATE_GOLDEN=1 (README, Golden item buffers)";
    const ItemBufferDump e = loadExpected(c, scene);
    const IdComparison ids = compareIds(e.layout, e.ids, actual.ids);

    const size_t allowed = glEdgeAllowance(actual.renderer, e.ids.size());

    // Rows: the reference's IDs through today's table against the rendered row. Each differing pixel
    // moves its weight from one patch to another, so no entry may differ by more than their total weight
    // (plus the reduction's rounding).
    const std::vector<double> expectedRow = reduceItemBufferDump(e);
    const DeltaFormFactorTable& table = cachedTable(e.layout, e.rule);
    double rowError = 0.0, movedWeight = 0.0;
    for (size_t k = 0; k < row.size(); ++k) rowError = std::max(rowError, std::abs(row[k] - expectedRow[k]));
    for (size_t k = 0; k < e.ids.size(); ++k) movedWeight += e.ids[k] != actual.ids[k] ? table.weights[k] : 0.0;
    const double maxRowError = movedWeight + 1e-14;
    // Depth where both saw the same patch: the same surface, so the same distance to float rounding
    // (reversed-Z: near / depth, ~1e-7 relative); the bound is 1e-5 relative.
    size_t depthOff = 0;
    double depthError = 0.0;
    for (size_t k = 0; k < e.ids.size(); ++k) {
        if (e.ids[k] != actual.ids[k]) continue;
        const double a = actual.depth[k], b = e.depth[k];
        const bool infinite = std::isinf(a) || std::isinf(b);
        if (!infinite) depthError = std::max(depthError, std::abs(a - b) / std::abs(b));
        depthOff += infinite ? a != b : std::abs(a - b) > 1e-5 * std::abs(b);
    }
    std::printf(
        "[ golden   ] %s (%s, %s): %zu of %zu IDs differ (%zu interior, %zu allowed), row error %.3g "
        "(bound %.3g), depth error %.3g relative\n",
        c.name.c_str(), actual.backend.c_str(), actual.renderer.c_str(), ids.mismatches, e.ids.size(), ids.interior,
        allowed, rowError, maxRowError, depthError);
    EXPECT_EQ(ids.interior, 0u) << "mismatches away from edges: holes or wrong patches";
    EXPECT_LE(ids.mismatches, allowed) << actual.renderer;
    EXPECT_LE(rowError, maxRowError);
    EXPECT_EQ(depthOff, 0u) << "depths differ by more than 1e-5 relative where the IDs agree";
    if (ids.interior > 0 || ids.mismatches > allowed || rowError > maxRowError || depthOff > 0)
        writeFailure(c.name + "_" + test::backendName(backend), e, actual);
}

std::string glCaseName(const ::testing::TestParamInfo<std::tuple<GoldenCase, GlBackend>>& info) {
    return std::get<0>(info.param).name + "_" + test::backendName(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Expected, GoldenGl,
                         ::testing::Combine(::testing::ValuesIn(goldenCases()),
                                            ::testing::Values(GlBackend::Egl, GlBackend::OsMesa)),
                         glCaseName);
#endif

INSTANTIATE_TEST_SUITE_P(Expected, Golden, ::testing::ValuesIn(goldenCases()),
                         [](const ::testing::TestParamInfo<GoldenCase>& param) { return param.param.name; });

// The failure path itself: a reference with one changed pixel produces both files, the difference
// image marking exactly that pixel.
TEST(GoldenFailure, WritesActualAndDifferenceImages) {
    ItemBufferDump e;
    e.layout = ItemBufferLayout::plane(4, 1.0);
    e.ids.assign(16, kNoPatch);
    e.depth.assign(16, std::numeric_limits<float>::infinity());
    e.patchCount = 2;
    ItemBufferDump a = e;
    a.ids[5] = 1;
    a.depth[5] = 1.0f;
    const std::string dir = std::string(FF_BUILD_DIR) + "/golden-failures";
    std::filesystem::remove(dir + "/selftest.actual.exr");
    std::filesystem::create_directories(dir);
    writeItemBufferExr(dir + "/selftest.actual.exr", a);
    writeItemBufferDiffExr(dir + "/selftest.diff.exr", e, a);
    EXPECT_EQ(readItemBufferExr(dir + "/selftest.actual.exr").ids, a.ids);
    const IdComparison ids = compareIds(e.layout, e.ids, a.ids);
    EXPECT_EQ(ids.mismatches, 1u);
    EXPECT_EQ(ids.interior, 0u);  // its neighbours differ in the actual buffer: an edge pixel
    // The difference image is not a dump: `reduce` calls it foreign.
    try {
        readItemBufferExr(dir + "/selftest.diff.exr");
        ADD_FAILURE() << "a difference image read as a dump";
    } catch (const InputError& err) {
        EXPECT_NE(std::string(err.what()).find("foreign"), std::string::npos) << err.what();
    }
    std::filesystem::remove(dir + "/selftest.actual.exr");
    std::filesystem::remove(dir + "/selftest.diff.exr");
}

}  // namespace
}  // namespace ff
