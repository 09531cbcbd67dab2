// formfactor render end to end: the default render of the Cornell box with its blocks (a PNG of at least
// 256 × 256 whose left wall is red and right wall green, read back with libpng), a second method's image
// and the difference, smooth shading, the report, and every bad input with exit 2, the problem named and
// no image left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/png_read.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

test::CommandResult ff(const std::string& args) { return test::runCommand(kExe + " " + args); }

// The mean colour of the pixels in [x0, x1) × [y0, y1), as fractions of the image.
struct Mean {
    double r = 0, g = 0, b = 0;
};
Mean meanColour(const test::PngImage& image, double x0, double x1, double y0, double y1) {
    Mean m;
    int n = 0;
    for (int y = int(y0 * image.height); y < int(y1 * image.height); ++y)
        for (int x = int(x0 * image.width); x < int(x1 * image.width); ++x, ++n) {
            m.r += image.at(x, y)[0];
            m.g += image.at(x, y)[1];
            m.b += image.at(x, y)[2];
        }
    m.r /= n, m.g /= n, m.b /= n;
    return m;
}

class RenderCli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-render"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    void write(const std::string& name, const std::string& text) const {
        std::ofstream(path(name), std::ios::binary) << text;
    }
    std::string dir_;
};

TEST_F(RenderCli, TheDefaultRenderShowsTheCornellBox) {
    const test::CommandResult r = ff("render 'builtin:cornell?blocks=1' --output " + path("cornell.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("adaptive (no --method: patches may hide one another"), std::string::npos) << r.out;
    const test::PngImage image = test::readPng(path("cornell.png"));
    ASSERT_TRUE(image.error.empty()) << image.error;
    EXPECT_GE(image.width, 256);
    EXPECT_GE(image.height, 256);
    // The camera looks through the open side: the left wall fills the left tenth of the image at mid
    // height, the right wall the right tenth. In the warm light (17, 12, 4) the red wall (0.63, 0.065,
    // 0.05) sends 14 times more red than green, the green wall (0.14, 0.45, 0.091) 2.3 times more green
    // than red, before the light between the walls and the sRGB encoding (about a 2.4th root) narrow it.
    const Mean left = meanColour(image, 0.03, 0.12, 0.3, 0.7), right = meanColour(image, 0.88, 0.97, 0.3, 0.7);
    EXPECT_GT(left.r, 2.0 * left.g) << left.r << " " << left.g << " " << left.b;
    EXPECT_GT(left.r, 2.0 * left.b);
    EXPECT_GT(left.r, 100.0);
    EXPECT_GT(right.g, 1.25 * right.r) << right.r << " " << right.g << " " << right.b;
    EXPECT_GT(right.g, 1.5 * right.b);
    EXPECT_GT(right.g, 80.0);
    // The light, in the middle of the ceiling near the top, is white.
    const Mean light = meanColour(image, 0.48, 0.52, 0.13, 0.14);
    EXPECT_EQ(light.r + light.g + light.b, 3 * 255.0);
}

TEST_F(RenderCli, ASecondMethodsImageAndTheDifference) {
    const std::string common = "render 'builtin:cornell?n=1' --patch-size 0.2 --width 64 --height 48 --samples 2 ";
    const test::CommandResult r =
        ff(common + "--output " + path("a.png") + " --compare-method contour --order 4 --compare-output " +
           path("b.png") + " --difference " + path("d.png") + " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* name : {"a.png", "b.png", "d.png"}) {
        const test::PngImage image = test::readPng(path(name));
        ASSERT_TRUE(image.error.empty()) << name << ": " << image.error;
        EXPECT_EQ(image.width, 64) << name;
        EXPECT_EQ(image.height, 48) << name;
    }
    std::ifstream in(path("r.json"));
    const nlohmann::json report = nlohmann::json::parse(in);
    EXPECT_EQ(report["factors"]["method"], "exact");  // nothing in the empty box hides a patch
    EXPECT_EQ(report["compare"]["factors"]["method"], "contour");
    // Four walls of 5 × 5; the ceiling cut around the light into 1 × 0.41 bands in front and behind (5 × 3
    // each), 0.38 × 0.19 pieces left and right of it (2 × 1 each), and the light's 0.23 × 0.19 (2 × 1).
    EXPECT_EQ(report["mesh"]["patches"], 4 * 25 + 2 * 15 + 2 * 2 + 2);
    // contour at order 4 against the closed form: its rows at shared edges are off by ~1e-3, which a
    // closed room's interreflection carries into every patch.
    const double maxDifference = report["compare"]["radiosity_difference"]["max"];
    EXPECT_GT(maxDifference, 0.0);
    EXPECT_LT(maxDifference, 0.05);
    EXPECT_GT(report["compare"]["difference_gain"].get<double>(), 1.0);
    // The first image does not depend on the comparison.
    ASSERT_EQ(ff(common + "--quiet --output " + path("alone.png")).exitCode, 0);
    EXPECT_EQ(test::readPng(path("alone.png")).rgb, test::readPng(path("a.png")).rgb);
}

TEST_F(RenderCli, SmoothShadingMaterialsAndLights) {
    write("m.csv", "surface,r,g,b,emission_r,emission_g,emission_b\nfloor,0.1,0.7,0.1,0,0,0\n");
    const std::string common = "render builtin:cornell --patch-size 0.25 --width 48 --height 48 --quiet ";
    ASSERT_EQ(ff(common + "--output " + path("flat.png")).exitCode, 0);
    const test::CommandResult smooth = ff(common + "--smooth --output " + path("smooth.png"));
    ASSERT_EQ(smooth.exitCode, 0) << smooth.err;
    EXPECT_NE(test::readPng(path("flat.png")).rgb, test::readPng(path("smooth.png")).rgb);
    // The front of the floor, at the bottom of the image: white, green, then the light (white light).
    const Mean white = meanColour(test::readPng(path("flat.png")), 0.4, 0.6, 0.88, 0.95);
    ASSERT_EQ(ff(common + "--materials " + path("m.csv") + " --output " + path("green.png")).exitCode, 0);
    const Mean green = meanColour(test::readPng(path("green.png")), 0.4, 0.6, 0.88, 0.95);
    EXPECT_GT(green.g, 1.5 * green.r) << green.r << " " << green.g << " " << green.b;
    EXPECT_GT(green.g, 1.5 * green.b);
    ASSERT_EQ(ff(common + "--lights floor --output " + path("lit.png")).exitCode, 0);
    const Mean lit = meanColour(test::readPng(path("lit.png")), 0.4, 0.6, 0.88, 0.95);
    EXPECT_GT(lit.r + lit.g + lit.b, white.r + white.g + white.b);
    EXPECT_NEAR(lit.r, lit.b, 0.1 * lit.b);  // what it emits outshines what it reflects of the warm walls
}

struct BadRender {
    const char* name;
    std::string options;
    const char* message;
};

class BadRenderCli : public RenderCli, public ::testing::WithParamInterface<BadRender> {};

TEST_P(BadRenderCli, ExitsTwoNamingTheProblem) {
    write("unknown.csv", "surface,r,g,b,emission_r,emission_g,emission_b\nlefty,0.5,0.5,0.5,0,0,0\n");
    write("number.csv", "surface,r,g,b,emission_r,emission_g,emission_b\n\nleft,0.5,x,0.5,0,0,0\n");
    write("dark.csv", "surface,r,g,b,emission_r,emission_g,emission_b\nlight,0.5,0.5,0.5,0,0,0\n");
    std::string options = GetParam().options;
    for (size_t at; (at = options.find("DIR/")) != std::string::npos;) options.replace(at, 4, dir_ + "/");
    const test::CommandResult r = ff("render builtin:cornell --output " + path("out.png") + " " + options);
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    std::string message = GetParam().message;
    for (size_t at; (at = message.find("DIR/")) != std::string::npos;) message.replace(at, 4, dir_ + "/");
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("out.png")));
}

INSTANTIATE_TEST_SUITE_P(
    RenderCli, BadRenderCli,
    ::testing::Values(
        BadRender{"unknown_surface", "--materials DIR/unknown.csv",
                  "DIR/unknown.csv:2: unknown surface 'lefty' (the scene's surfaces: floor, ceiling, back, left, "
                  "right, light)"},
        BadRender{"bad_number", "--materials DIR/number.csv", "DIR/number.csv:3: g 'x' is not a number"},
        BadRender{"missing_file", "--materials DIR/none.csv", "DIR/none.csv: cannot open the materials file"},
        BadRender{"nothing_emits", "--materials DIR/dark.csv", "DIR/dark.csv: no surface of builtin:cornell emits"},
        BadRender{"unknown_light", "--lights floor,sun", "--lights: unknown surface 'sun'"},
        BadRender{"zero_width", "--width 0", "--width/--height: must be 1 to 16384 pixels a side, got 0x512"},
        BadRender{"zero_height", "--height 0", "got 512x0"},
        BadRender{"fov", "--fov 180", "--fov: must be in (0, 180) degrees, got 180"},
        BadRender{"sees_nothing", "--camera 0.5,-2,0.5:0.5,-3,0.5",
                  "--camera: the camera at 0.5,-2,0.5 looking at 0.5,-3,0.5 sees no front face of the scene"},
        BadRender{"eye_on_target", "--camera 1,1,1:1,1,1", "--camera: the eye 1,1,1 is on the target"},
        BadRender{"up_along_view", "--camera 0.5,-2,0.5:0.5,-2,3", "gives the image no up"},
        BadRender{"camera_syntax", "--camera 1,2,3", "--camera: expected EYE:TARGET or EYE:TARGET:UP"},
        BadRender{"camera_number", "--camera 1,2,x:0,0,0", "--camera: expected X,Y,Z with three numbers"},
        BadRender{"patch_size", "--patch-size 1e-3", "--patch-size: splitting builtin:cornell's patches"},
        BadRender{"compare_alone", "--compare-method hemicube", "--compare-method: writes its image with"},
        BadRender{"difference_alone", "--difference DIR/d.png", "name it with --compare-method"},
        BadRender{"not_png", "--compare-method exact --compare-output DIR/b.jpg", "DIR/b.jpg: --compare-output writes a PNG"},
        BadRender{"sparse", "--sparse", "--sparse: render solves the light on the dense matrix"}),
    [](const ::testing::TestParamInfo<BadRender>& param) { return std::string(param.param.name); });

TEST_F(RenderCli, TheOutputMustBeAPng) {
    const test::CommandResult r = ff("render builtin:cornell --output " + path("out.jpg"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--output writes a PNG image: name it *.png"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ff
