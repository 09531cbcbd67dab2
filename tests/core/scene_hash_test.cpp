// Scene hashes (what `reduce FILE.exr SCENE` checks) and receiver index lists (--dump-receivers).
#include "core/scene_hash.h"

#include <gtest/gtest.h>

#include <string>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "core/receivers.h"

namespace ff {
namespace {

TEST(SceneHash, StableAcrossLoadsAndSensitiveToGeometry) {
    const Scene a = makeBuiltinScene("builtin:cube"), b = makeBuiltinScene("builtin:cube");
    EXPECT_EQ(sceneHash(a), sceneHash(b));
    // A value pinned once: the hash must not depend on the process, the build or the platform.
    EXPECT_EQ(sceneHashString(a), "fnv1a64:5cd04366f58eb463");
    EXPECT_NE(sceneHash(a), sceneHash(makeBuiltinScene("builtin:cube?n=2")));
    EXPECT_NE(sceneHash(a), sceneHash(makeBuiltinScene("builtin:cube?scale=2")));
    EXPECT_NE(sceneHash(a), sceneHash(makeBuiltinScene("builtin:cube?tx=1")));
    Scene moved = a;
    moved.patches[3].vertices[1].x += 1e-12;
    EXPECT_NE(sceneHash(a), sceneHash(moved));
    Scene swapped = a;
    std::swap(swapped.patches[0], swapped.patches[1]);
    EXPECT_NE(sceneHash(a), sceneHash(swapped));
    Scene renamed = a;  // labels and the source's name are not geometry
    renamed.source = "elsewhere.obj";
    for (std::string& label : renamed.surfaces) label += "x";
    EXPECT_EQ(sceneHash(a), sceneHash(renamed));
    Scene negativeZero = a;
    for (Patch& p : negativeZero.patches)
        for (Vec3& v : p.vertices)
            if (v.x == 0.0) v.x = -0.0;
    EXPECT_EQ(sceneHash(a), sceneHash(negativeZero));
}

TEST(IndexList, SinglesAndRangesSortedWithoutRepeats) {
    EXPECT_EQ(parseIndexList("0", "--x"), (std::vector<size_t>{0}));
    EXPECT_EQ(parseIndexList("12,0,5,10-12", "--x"), (std::vector<size_t>{0, 5, 10, 11, 12}));
    EXPECT_EQ(parseIndexList("3-3", "--x"), (std::vector<size_t>{3}));
}

TEST(IndexList, RejectsWithTheOptionAndTheText) {
    for (const std::string bad : {"", ",", "1,", "a", "-1", "1-", "5-2", "1.5", "1 2", "0-99999999"}) {
        try {
            parseIndexList(bad, "--dump-receivers");
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), "--dump-receivers");
            EXPECT_NE(e.message().find("'" + bad + "'"), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace ff
