// The .vtu outputs (io/vtu_writer.h) read back by VTK's own reader (vtkXMLUnstructuredGridReader from
// python3-vtk9, through tests/cli/read_vtu.py), in both encodings: compute's geometry, areas, surface
// table, row sums and chosen row against the scene and F.csv; solve's fields against R.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/builtin_scenes.h"
#include "core/coincidence.h"
#include "io/matrix_writer.h"
#include "io/vtu_writer.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

test::CommandResult ff(const std::string& args) {
    return test::runCommand(kExe + " " + args);
}

class Vtu : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-vtu"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }

    // What VTK reads from each file ({path: contents}, one python for all: importing vtk is most of a
    // run), or null (the test is then skipped) without python3-vtk9.
    nlohmann::json readWithVtk(const std::vector<std::string>& files) {
        if (!std::filesystem::exists("/usr/bin/python3")) return nullptr;
        std::string command = "/usr/bin/python3 " + std::string(FF_SOURCE_DIR) + "/tests/cli/read_vtu.py";
        for (const std::string& f : files) command += " " + f;
        const auto r = test::runCommand(command);
        if (r.exitCode != 0 && r.err.find("No module named") != std::string::npos) return nullptr;
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.err.find("ERROR"), std::string::npos) << r.err;  // VTK reports parse errors on stderr
        return nlohmann::json::parse(r.out);
    }

    std::string dir_;
};

// Doubles as VTK gives them back: null for NaN.
double value(const nlohmann::json& v) {
    return v.is_null() ? std::nan("") : v.get<double>();
}

TEST_F(Vtu, ComputeWritesTheSceneAreasRowSumsAndARowThatVtkReads) {
    const std::string spec = "builtin:cornell?blocks=1&n=2&tx=1e6";
    const Scene scene = makeBuiltinScene(spec);
    const std::vector<double> areas = separatedAreas(scene);
    const size_t k = 7;
    std::vector<std::string> files;
    for (const std::string format : {"binary", "ascii"}) {
        files.push_back(path("S_" + format + ".vtu"));
        const auto r = ff("compute '" + spec + "' --method exact --quiet --output " + path("F.csv") + " --vtu " +
                          files.back() + " --vtu-row 7 --vtu-format " + format);
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const nlohmann::json read = readWithVtk(files);
    if (read.is_null()) GTEST_SKIP() << "no python3-vtk9 (scripts/setup.sh installs it)";
    const Matrix f = readMatrix(path("F.csv"));
    for (const std::string& file : files) {
        const nlohmann::json& v = read[file];
        const size_t n = scene.patches.size();
        ASSERT_EQ(v["cells"], n) << file;
        const auto& cells = v["cell_data"];
        for (size_t i = 0; i < n; ++i) {
            EXPECT_EQ(v["types"][i], 7) << "VTK_POLYGON";
            const Patch& p = scene.patches[i];
            ASSERT_EQ(v["points"][i].size(), p.vertices.size());
            for (size_t m = 0; m < p.vertices.size(); ++m)
                for (int c = 0; c < 3; ++c)  // Float64 and 17 digits: absolute coordinates at 1e6, exactly
                    EXPECT_EQ(v["points"][i][m][c].get<double>(), scene.origin[c] + p.vertices[m][c]);
            EXPECT_EQ(cells["patch"][i], i);
            EXPECT_EQ(cells["surface"][i], p.surface);
            EXPECT_EQ(value(cells["area"][i]), areas[i]);
            double sum = 0.0;
            for (size_t j = 0; j < n; ++j) sum += f(i, j);
            EXPECT_EQ(value(cells["row_sum"][i]), sum) << "row " << i;  // the same sum in the same order
            EXPECT_EQ(value(cells["F_row_7"][i]), f(k, i)) << "column " << i;
        }
        EXPECT_EQ(v["field_data"]["surface_names"], nlohmann::json(scene.surfaces));
        EXPECT_EQ(v["field_data"]["F_row_patch"], nlohmann::json::array({7}));
    }
}

TEST_F(Vtu, SolveWritesRadiosityFluxTemperatureAndEmissivityThatVtkReads) {
    std::ofstream(path("bc.csv")) << "surface,emissivity,temperature,flux\nfloor,0.5,300,\nceiling,0.9,,200\n"
                                     "back,0.8,350,\nleft,0.2,300,\nright,1,,0\n\"short_block\",0.6,400,\n"
                                     "tall_block,0.3,,-5\n";
    std::vector<std::string> files;
    for (const std::string format : {"binary", "ascii"}) {
        files.push_back(path("R_" + format + ".vtu"));
        const auto r = ff("solve 'builtin:cornell?blocks=1&n=2' --method exact --quiet --boundary " + path("bc.csv") +
                          " --output " + path("R.csv") + " --vtu " + files.back() + " --vtu-format " + format);
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const nlohmann::json read = readWithVtk(files);
    if (read.is_null()) GTEST_SKIP() << "no python3-vtk9 (scripts/setup.sh installs it)";
    for (const std::string& file : files) {
        const nlohmann::json& v = read[file];
        std::ifstream in(path("R.csv"));
        std::string line;
        std::getline(in, line);
        const auto& cells = v["cell_data"];
        size_t i = 0;
        for (; std::getline(in, line); ++i) {
            std::stringstream s(line);
            std::string field[7];
            for (std::string& x : field) std::getline(s, x, ',');
            // Both print 17 significant digits or store the bits: the same doubles.
            EXPECT_EQ(value(cells["area"][i]), std::stod(field[2])) << i;
            EXPECT_EQ(value(cells["emissivity"][i]), std::stod(field[3])) << i;
            EXPECT_EQ(value(cells["temperature"][i]), std::stod(field[4])) << i;
            EXPECT_EQ(value(cells["radiosity"][i]), std::stod(field[5])) << i;
            EXPECT_EQ(value(cells["flux"][i]), std::stod(field[6])) << i;
            EXPECT_EQ(v["field_data"]["surface_names"][cells["surface"][i].get<size_t>()], field[1]) << i;
        }
        EXPECT_EQ(i, v["cells"].get<size_t>());
        EXPECT_TRUE(cells.contains("irradiation"));
    }
}

TEST_F(Vtu, BadVtuOptionsAreRefused) {
    const auto name = ff("compute builtin:cube --quiet --vtu " + path("S.txt"));
    EXPECT_EQ(name.exitCode, 2);
    EXPECT_NE(name.err.find("name it *.vtu"), std::string::npos) << name.err;
    const auto row = ff("compute builtin:cube --quiet --vtu " + path("S.vtu") + " --vtu-row 6");
    EXPECT_EQ(row.exitCode, 2);
    EXPECT_NE(row.err.find("--vtu-row: there is no patch 6: builtin:cube has 6 (0 to 5)"), std::string::npos)
        << row.err;
    const auto negative = ff("compute builtin:cube --quiet --vtu " + path("S.vtu") + " --vtu-row -1");
    EXPECT_EQ(negative.exitCode, 2) << negative.err;
    const auto alone = ff("compute builtin:cube --quiet --vtu-row 1");
    EXPECT_EQ(alone.exitCode, 2);
    EXPECT_NE(alone.err.find("--vtu-row: needs --vtu"), std::string::npos) << alone.err;
    EXPECT_FALSE(std::filesystem::exists(path("S.vtu")));
}

TEST(Base64, EncodesTheRfc4648Vectors) {
    const auto encode = [](const std::string& s) {
        return base64(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(s.data()), s.size()));
    };
    EXPECT_EQ(encode(""), "");
    EXPECT_EQ(encode("f"), "Zg==");
    EXPECT_EQ(encode("fo"), "Zm8=");
    EXPECT_EQ(encode("foo"), "Zm9v");
    EXPECT_EQ(encode("foob"), "Zm9vYg==");
    EXPECT_EQ(encode("fooba"), "Zm9vYmE=");
    EXPECT_EQ(encode("foobar"), "Zm9vYmFy");
}

}  // namespace
}  // namespace ff
