// The camera (render/camera.h): framing keeps the whole scene in view, the Cornell box's default looks
// through its open side, and every camera that looks nowhere is refused with its parameter. The light
// per channel (render/light.h): a furnace per colour channel, E_c / (1 − ρ_c).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "core/error.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/preset.h"

namespace ff {
namespace {

// Where an absolute point lands in the image, in pixels (x right, y down).
std::pair<double, double> project(const CameraFrame& f, const Scene& scene, const Vec3& point) {
    const Vec3 d = point - scene.origin - f.eye;
    const double z = dot(d, f.forward);
    return {(dot(d, f.right) / (z * f.tanHalfX) + 1.0) * 0.5 * f.width,
            (1.0 - dot(d, f.up) / (z * f.tanHalfY)) * 0.5 * f.height};
}

TEST(CameraTest, FramingKeepsEveryCornerInView) {
    for (const char* spec : {"builtin:cornell?blocks=1", "builtin:furnished-room", "builtin:cube?tx=1e6&scale=3"}) {
        const Scene scene = makeBuiltinScene(spec);
        const RenderPreset preset = renderPreset(scene);
        for (const auto& [w, h] : {std::pair{512, 512}, {640, 360}}) {
            const Camera c = framingCamera(scene, preset.viewDirection, preset.up, preset.fovY, w, h);
            const CameraFrame f = cameraFrame(c, scene);
            double nearest = 1e300;
            for (const Vec3& v : scene.vertices) {
                const auto [x, y] = project(f, scene, scene.origin + v);
                // Inside the image with the 3% margin (up to rounding), and one corner near its border.
                EXPECT_GE(x, -1e-9) << spec;
                EXPECT_LE(x, w + 1e-9) << spec;
                EXPECT_GE(y, -1e-9) << spec;
                EXPECT_LE(y, h + 1e-9) << spec;
                nearest = std::min({nearest, x, y, w - x, h - y});
            }
            EXPECT_LT(nearest, 0.03 * std::max(w, h)) << spec << " " << w << "x" << h;
        }
    }
}

TEST(CameraTest, TheCornellBoxIsSeenThroughItsOpenSide) {
    const Scene room = makeBuiltinScene("builtin:cornell");
    const RenderPreset preset = renderPreset(room);
    const Camera c = framingCamera(room, preset.viewDirection, preset.up, preset.fovY, 512, 512);
    EXPECT_NEAR(c.eye.x, 0.5, 1e-15);
    EXPECT_NEAR(c.eye.z, 0.5, 1e-15);
    EXPECT_LT(c.eye.y, 0.0);  // in front of the open side y = 0
    // The open side's edges fill the view but for the margin: 0.5 / (0.5 - eye.y) = tan 20° / 1.03.
    EXPECT_NEAR(0.5 / -c.eye.y, std::tan(20.0 * std::numbers::pi / 180.0) / 1.03, 1e-12);
}

TEST(CameraTest, ACameraThatLooksNowhereIsRefused) {
    const Scene room = makeBuiltinScene("builtin:cornell");
    struct Case {
        Camera camera;
        const char* parameter;
        const char* message;
    };
    Camera eyeOnTarget, upAlongView, noFov, noPixels, tooMany, notFinite;
    eyeOnTarget.eye = eyeOnTarget.target = {1, 2, 3};
    upAlongView.eye = {0, 0, 0};
    upAlongView.target = {0, 0, 5};
    noFov.target = {0, 1, 0};
    noFov.fovY = 0.0;
    noPixels.target = {0, 1, 0};
    noPixels.width = 0;
    tooMany.target = {0, 1, 0};
    tooMany.height = 20000;
    notFinite.target = {0, NAN, 0};
    for (const Case& c : {Case{eyeOnTarget, "camera", "is on the target"}, Case{upAlongView, "camera", "gives the image no up"},
                          Case{noFov, "field of view", "(0, 180)"}, Case{noPixels, "image size", "got 0x512"},
                          Case{tooMany, "image size", "got 512x20000"}, Case{notFinite, "camera", "finite"}}) {
        try {
            cameraFrame(c.camera, room);
            ADD_FAILURE() << "no error for " << c.message;
        } catch (const InputError& e) {
            EXPECT_EQ(e.parameter(), c.parameter) << e.what();
            EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
        }
    }
}

TEST(SceneLightTest, FurnacePerChannel) {
    const Scene cube = makeBuiltinScene("builtin:cube?n=2");
    const Matrix f = computePairMatrix(cube, PairOptions{});
    PatchMaterials m;
    m.reflectance.assign(cube.patches.size(), Rgb{0.0, 0.5, 0.9});
    m.emission.assign(cube.patches.size(), Rgb{1.0, 2.0, 0.5});
    const SceneLight light = solveSceneLight(f, cube, m);
    // Rows of the closed cube sum to 1 within 2e-14; LU rounding grows with 1 / (1 − ρ) (see light_test).
    for (const Rgb& b : light.radiosity) {
        EXPECT_NEAR(b.r, 1.0, 1e-13);
        EXPECT_NEAR(b.g, 4.0, 4e-13);
        EXPECT_NEAR(b.b, 5.0, 5e-12);
    }
    EXPECT_TRUE(light.warnings.empty());
}

}  // namespace
}  // namespace ff
