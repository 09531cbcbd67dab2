// Materials (render/materials.h, render/preset.h): the presets' colours, lights and cameras; the
// materials file and every malformed one (file, line, problem); --lights; a scene without light.
#include "render/materials.h"

#include <gtest/gtest.h>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "render/preset.h"

namespace ff {
namespace {

const char* kHeader = "surface,r,g,b,emission_r,emission_g,emission_b\n";

struct Fixture {
    Scene room = makeBuiltinScene("builtin:cornell?n=2");
    RenderPreset preset = renderPreset(room);
    Scene mesh = refineScene(room, 0.0, preset.cutouts);
    Materials materials = presetMaterials(preset, mesh);
    const Material& of(const std::string& surface) const {
        const auto at = std::find(mesh.surfaces.begin(), mesh.surfaces.end(), surface);
        return materials.surfaces[size_t(at - mesh.surfaces.begin())];
    }
};

TEST(MaterialsTest, TheCornellBoxInItsClassicColours) {
    const Fixture f;
    EXPECT_EQ(f.preset.name, "cornell");
    EXPECT_EQ(f.of("left").reflectance, Rgb(0.63, 0.065, 0.05));
    EXPECT_EQ(f.of("right").reflectance, Rgb(0.14, 0.45, 0.091));
    for (const char* white : {"floor", "ceiling", "back"}) EXPECT_EQ(f.of(white).reflectance, Rgb(0.725, 0.71, 0.68));
    EXPECT_EQ(f.of("light").emission, Rgb(17, 12, 4));
    for (const char* dark : {"floor", "ceiling", "back", "left", "right"}) EXPECT_EQ(f.of(dark).emission, Rgb(0.0));
}

TEST(MaterialsTest, OtherScenesAreWhiteAndLitByTheirCeiling) {
    const Scene cube = makeBuiltinScene("builtin:cube?box=0.3");
    const RenderPreset preset = renderPreset(cube);
    EXPECT_EQ(preset.name, "default");
    EXPECT_TRUE(preset.cutouts.empty());
    const Materials m = presetMaterials(preset, cube);
    for (size_t s = 0; s < cube.surfaces.size(); ++s) {
        EXPECT_EQ(m.surfaces[s].reflectance, Rgb(0.75)) << cube.surfaces[s];
        // z1 (the top face, normal -z) is the highest surface facing down; the box's top faces up.
        EXPECT_EQ(m.surfaces[s].emission, Rgb(cube.surfaces[s] == "z1" ? 1.0 : 0.0)) << cube.surfaces[s];
    }
    // Two squares facing each other: the top one faces down.
    const Scene squares = makeBuiltinScene("builtin:parallel-squares");
    const Materials ms = presetMaterials(renderPreset(squares), squares);
    EXPECT_EQ(ms.surfaces[1].emission, Rgb(1.0));
    EXPECT_EQ(ms.surfaces[0].emission, Rgb(0.0));
}

TEST(MaterialsTest, TheFileSetsTheSurfacesItNames) {
    Fixture f;
    applyMaterials(f.materials,
                   std::string("# a comment\n") + "emission_b,emission_g,emission_r,b,g,r,surface\n" +
                       "0,0,0,0.9,0.1,0.2,left\r\n\"0.5\", 0.5 ,+0.5,0,0,0,\"back\"\n",
                   "m.csv", f.mesh);
    EXPECT_EQ(f.of("left").reflectance, Rgb(0.2, 0.1, 0.9));
    EXPECT_EQ(f.of("left").line, 3);
    EXPECT_EQ(f.of("back").emission, Rgb(0.5));
    EXPECT_EQ(f.of("back").reflectance, Rgb(0.0));
    EXPECT_EQ(f.of("right").reflectance, Rgb(0.14, 0.45, 0.091));  // not named: the preset's
    EXPECT_EQ(f.materials.source, "m.csv");
}

struct BadFile {
    const char* name;
    std::string text;
    int line;
    const char* message;
};

class BadMaterials : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadMaterials, NameFileLineAndProblem) {
    Fixture f;
    const BadFile& bad = GetParam();
    try {
        applyMaterials(f.materials, bad.text, "m.csv", f.mesh);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "m.csv");
        EXPECT_EQ(e.line(), bad.line) << e.what();
        EXPECT_NE(e.message().find(bad.message), std::string::npos) << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(
    MaterialsTest, BadMaterials,
    ::testing::Values(
        BadFile{"empty", "", 0, "no header"},
        BadFile{"unknown_column", "surface,r,g,b,emission_r,emission_g,emission_b,shine\n", 1, "unknown column 'shine'"},
        BadFile{"missing_column", "surface,r,g,b,emission_r,emission_g\n", 1, "no column emission_b"},
        BadFile{"repeated_column", "surface,r,r,g,b,emission_r,emission_g,emission_b\n", 1, "appears twice"},
        BadFile{"fields", std::string(kHeader) + "left,0.5,0.5,0.5,0,0\n", 2, "expected 7 fields"},
        BadFile{"unknown_surface", std::string(kHeader) + "lefty,0.5,0.5,0.5,0,0,0\n", 2,
                "unknown surface 'lefty' (the scene's surfaces: floor, ceiling, back, left, right, light)"},
        BadFile{"twice", std::string(kHeader) + "left,0.5,0.5,0.5,0,0,0\n\nleft,0.5,0.5,0.5,0,0,0\n", 4,
                "given twice (first on line 2)"},
        BadFile{"not_a_number", std::string(kHeader) + "left,0.5,half,0.5,0,0,0\n", 2, "g 'half' is not a number"},
        BadFile{"nan", std::string(kHeader) + "left,0.5,0.5,nan,0,0,0\n", 2, "b 'nan' is not a finite number"},
        BadFile{"reflectance_one", std::string(kHeader) + "left,1,0.5,0.5,0,0,0\n", 2, "reflectance r 1 is outside [0, 1)"},
        BadFile{"reflectance_negative", std::string(kHeader) + "left,0.5,-0.1,0.5,0,0,0\n", 2, "is outside [0, 1)"},
        BadFile{"emission_negative", std::string(kHeader) + "left,0.5,0.5,0.5,0,-2,0\n", 2, "emission_g -2 is negative"},
        BadFile{"quote", std::string(kHeader) + "\"left,0.5,0.5,0.5,0,0,0\n", 2, "not closed"}),
    [](const ::testing::TestParamInfo<BadFile>& param) { return std::string(param.param.name); });

TEST(MaterialsTest, LightsReplaceThePresetsLight) {
    Fixture f;
    setLights(f.materials, {"floor", "back"}, f.mesh);
    EXPECT_EQ(f.of("floor").emission, Rgb(1.0));
    EXPECT_EQ(f.of("back").emission, Rgb(1.0));
    EXPECT_EQ(f.of("light").emission, Rgb(0.0));
    try {
        setLights(f.materials, {"sun"}, f.mesh);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.parameter(), "lights");
        EXPECT_NE(e.message().find("unknown surface 'sun'"), std::string::npos) << e.what();
    }
}

TEST(MaterialsTest, ASceneWithoutLightIsRefused) {
    Fixture f;
    const PatchMaterials lit = patchMaterials(f.materials, f.mesh);
    EXPECT_EQ(lit.reflectance.size(), f.mesh.patches.size());
    applyMaterials(f.materials, std::string(kHeader) + "light,0.78,0.78,0.78,0,0,0\n", "dark.csv", f.mesh);
    try {
        patchMaterials(f.materials, f.mesh);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "dark.csv");
        EXPECT_NE(e.message().find("emits light"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace ff
