// `formfactor dump`, `reduce` and `compute --dump-item-buffers` end to end: a dump reduces to exactly
// the row `point` prints, compute's dumps are the rows of its matrix, and every bad path or file is a
// clear error with exit code 2.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/builtin_scenes.h"
#include "core/scene_hash.h"
#include "exr/minimal_exr.h"
#include "exr/item_buffer_exr.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

test::CommandResult ff(const std::string& args) {
    return test::runCommand(kExe + " " + args);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream s(text);
    for (std::string line; std::getline(s, line);) out.push_back(line);
    return out;
}


class ExrCli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-exr-cli"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

struct DumpCase {
    std::string scene, receiver, options;
};

// `reduce` rebuilds the exact double table from the header and reduces the stored IDs: the very same
// CSV line as `point`, digit for digit, with or without the scene.
TEST_F(ExrCli, ReduceOfADumpPrintsExactlyThePointRow) {
    const DumpCase cases[] = {
        {"builtin:cube", "--at 0.3,0.6,0 --normal 0,0,1", "--method hemicube --resolution 32"},
        {"'builtin:cornell?blocks=1'", "--at 50,40,300 --normal -1,-2,-1", "--method hemicube --resolution 64"},
        {"builtin:cube", "--at 0.5,0.5,0.5 --normal 1,2,3", "--method hemicube --resolution 16 --delta centre"},
        {"'builtin:cornell?blocks=1'", "--at 100,10,400 --normal 0,1,0",
         "--method plane --resolution 32 --plane-extent 3"},
    };
    for (const DumpCase& c : cases) {
        SCOPED_TRACE(c.scene + " " + c.receiver + " " + c.options);
        const auto d = ff("dump " + c.scene + " " + c.receiver + " " + c.options + " --output " + path("d.exr"));
        FF_SKIP_WITHOUT_GL(d);
        ASSERT_EQ(d.exitCode, 0) << d.err;
        EXPECT_NE(d.out.find(path("d.exr")), std::string::npos) << d.out;
        const auto p = ff("point " + c.scene + " " + c.receiver + " " + c.options);
        ASSERT_EQ(p.exitCode, 0) << p.err;
        const auto r = ff("reduce " + path("d.exr"));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.out, p.out);
        const auto withScene = ff("reduce " + path("d.exr") + " " + c.scene);
        ASSERT_EQ(withScene.exitCode, 0) << withScene.err;
        EXPECT_EQ(withScene.out, p.out);
    }
}

// The standard tool reads the dump and shows the channels and the attributes a person needs.
TEST_F(ExrCli, ExrheaderListsChannelsAndAttributes) {
    const auto d =
        ff("dump builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method plane --resolution 8 --output " + path("p.exr"));
    FF_SKIP_WITHOUT_GL(d);
    ASSERT_EQ(d.exitCode, 0) << d.err;
    if (!std::filesystem::exists("/usr/bin/exrheader")) GTEST_SKIP() << "exrheader not installed (package openexr)";
    const auto h = test::runCommand("/usr/bin/exrheader " + path("p.exr"));
    ASSERT_EQ(h.exitCode, 0) << h.err;
    for (const char* line : {"id, 32-bit unsigned integer",
                             "dff, 32-bit floating-point",
                             "depth, 32-bit floating-point",
                             "R, 16-bit floating-point",
                             "G, 16-bit floating-point",
                             "B, 16-bit floating-point",
                             "compression (type compression): zip",
                             "ffMethod (type string): \"plane\"",
                             "ffResolution (type int): 8",
                             "ffPlaneHalfWidth (type double): 10",
                             "ffDeltaRule (type string): \"exact\"",
                             "ffFaceLayout (type string): \"single plane 8x8",
                             "ffReceiver (type string): \"--at 0.5,0.5,0 --normal 0,0,1\"",
                             "ffReceiverPoint (type v3d)",
                             "ffReceiverNormal (type v3d)",
                             "ffBackend (type string): \"",
                             "ffSceneSource (type string): \"builtin:cube\"",
                             "ffSceneHash (type string): \"fnv1a64:5cd04366f58eb463\"",
                             "ffPatchCount (type int): 6",
                             "ffReceiverIndex (type int): -1",
                             "dataWindow (type box2i): (0 0) - (7 7)"})
        EXPECT_NE(h.out.find(line), std::string::npos) << line << "\n" << h.out;
}

// Dumps during compute: exactly the chosen receivers, the matrix unchanged, and (centroid receivers,
// weight A_i / A_i = 1) each dump's row is the matrix row of its patch, digit for digit.
TEST_F(ExrCli, ComputeDumpsTheChosenReceiversAndTheirRowsAreMatrixRows) {
    const std::string base = "compute 'builtin:cube?n=2' --method hemicube --resolution 16 --quiet --output ";
    const auto plain = ff(base + path("plain.csv"));
    FF_SKIP_WITHOUT_GL(plain);
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    const auto r = ff(base + path("F.csv") + " --report " + path("r.json") + " --dump-item-buffers " +
                      path("dumps/nested") + " --dump-receivers 12,0,5,10-11");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(slurp(path("F.csv")), slurp(path("plain.csv")));
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path("dumps/nested")))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"receiver-000000.exr", "receiver-000005.exr", "receiver-000010.exr",
                                               "receiver-000011.exr", "receiver-000012.exr"}));
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["item_buffer_dumps"]["receivers"], (std::vector<int>{0, 5, 10, 11, 12}));
    const std::vector<std::string> rows = lines(slurp(path("F.csv")));
    ASSERT_EQ(rows.size(), 24u);
    for (int k : {0, 5, 10, 11, 12}) {
        char name[32];
        std::snprintf(name, sizeof name, "receiver-%06d.exr", k);
        const std::string file = path("dumps/nested/") + name;
        const ItemBufferDump d = readItemBufferExr(file);
        EXPECT_EQ(d.receiverIndex, k);
        EXPECT_EQ(d.sceneSource, "builtin:cube?n=2");
        const auto red = ff("reduce " + file + " 'builtin:cube?n=2'");
        ASSERT_EQ(red.exitCode, 0) << red.err;
        EXPECT_EQ(red.out, rows[size_t(k)] + "\n") << name;
    }
    // Default: the first receiver only.
    const auto first = ff(base + path("G.csv") + " --dump-item-buffers " + path("first"));
    ASSERT_EQ(first.exitCode, 0) << first.err;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(path("first")), {}), 1);
    EXPECT_TRUE(std::filesystem::exists(path("first/receiver-000000.exr")));
}

// reduce needs no GL: a synthetic dump of builtin:cube's hash reduces, and against another scene fails.
TEST_F(ExrCli, ReduceChecksTheSceneHash) {
    ItemBufferDump d;
    d.layout = ItemBufferLayout::hemicube(4);
    d.ids.assign(size_t(d.layout.width * d.layout.height), 5);
    d.depth.assign(d.ids.size(), 1.0f);
    d.patchCount = 6;
    d.sceneSource = "builtin:cube";
    d.sceneHash = sceneHashString(makeBuiltinScene("builtin:cube"));
    writeItemBufferExr(path("d.exr"), d);
    const auto ok = ff("reduce " + path("d.exr") + " builtin:cube");
    ASSERT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_EQ(ok.out.substr(0, 10), "0,0,0,0,0,");  // every pixel is patch 5: the row is 0 but for its total
    EXPECT_NEAR(std::stod(ok.out.substr(10)), 1.0, 1e-14);
    const auto other = ff("reduce " + path("d.exr") + " 'builtin:cube?tx=1e-9'");
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_NE(other.err.find(path("d.exr") + ": was rendered from another scene"), std::string::npos) << other.err;
    EXPECT_NE(other.err.find(d.sceneHash), std::string::npos) << other.err;
    const auto missingScene = ff("reduce " + path("d.exr") + " /no/such/scene.obj");
    EXPECT_EQ(missingScene.exitCode, 2);
    EXPECT_NE(missingScene.err.find("/no/such/scene.obj"), std::string::npos) << missingScene.err;
}

struct BadCall {
    std::string args, message;  // {dir} is replaced by the test's directory
};

std::string expand(std::string s, const std::string& dir) {
    for (size_t at; (at = s.find("{dir}")) != std::string::npos;) s.replace(at, 5, dir);
    return s;
}

// Each exits 2 with a message naming the path (or option) and the problem, before any GL work, and
// leaves no matrix behind.
TEST_F(ExrCli, BadPathsAndFilesExitWith2) {
    std::ofstream(path("text.exr")) << "not an image\n";
    test::writeMinimalExr(path("foreign.exr"), 2, 2, {{"Y", 2, {0, 0, 0, 0}}});
    {
        ItemBufferDump d;
        d.layout = ItemBufferLayout::hemicube(16);
        d.ids.assign(size_t(d.layout.width * d.layout.height), kNoPatch);
        d.depth.assign(d.ids.size(), 2.0f);
        writeItemBufferExr(path("good.exr"), d);
        std::filesystem::copy_file(path("good.exr"), path("truncated.exr"));
        std::filesystem::resize_file(path("truncated.exr"), std::filesystem::file_size(path("good.exr")) / 2);
    }
    std::filesystem::create_directory(path("readonly"));
    std::ofstream(path("a-file"));
    const BadCall cases[] = {
        {"reduce {dir}/missing.exr", "{dir}/missing.exr: cannot read: no such file"},
        {"reduce {dir}/text.exr", "{dir}/text.exr: not an OpenEXR file"},
        {"reduce {dir}/foreign.exr", "{dir}/foreign.exr: foreign OpenEXR file"},
        {"reduce {dir}/truncated.exr", "{dir}/truncated.exr: corrupt or truncated OpenEXR file"},
        {"reduce {dir}", "{dir}: cannot read: it is a directory"},
        {"reduce", "file is required"},
        {"dump builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --output {dir}/d.png", "{dir}/d.png: the dump is OpenEXR"},
        {"dump builtin:cube --at 0.5,0.5,0 --normal 0,0,1", "--output is required"},
        {"dump builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method exact --output {dir}/d.exr", "exact"},
        {"dump builtin:cube --at 0.5,0.5 --normal 0,0,1 --output {dir}/d.exr", "--at"},
        {"compute builtin:cube --method hemicube --dump-item-buffers /proc/ff-dumps", "/proc/ff-dumps: cannot create"},
        {"compute builtin:cube --method hemicube --dump-item-buffers {dir}/a-file", "{dir}/a-file"},
        {"compute builtin:cube --method exact --dump-item-buffers {dir}/dumps", "only for --method hemicube or plane"},
        {"compute builtin:cube --method hemicube --dump-receivers 1", "--dump-receivers: needs --dump-item-buffers"},
        {"compute builtin:cube --method hemicube --dump-item-buffers {dir}/dumps --dump-receivers 1-x", "'1-x'"},
        {"compute builtin:cube --method hemicube --dump-item-buffers {dir}/dumps --dump-receivers 2,6",
         "there is no receiver 6: builtin:cube with --receivers centroid has 6 (0 to 5)"},
    };
    for (const BadCall& c : cases) {
        const std::string args = expand(c.args, dir_);
        const bool compute = args.rfind("compute", 0) == 0;
        const auto r = ff(args + (compute ? " --output " + path("F.csv") : ""));
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
        EXPECT_FALSE(std::filesystem::exists(path("F.csv"))) << args;
        if (test::noGl(r) && r.err.find("built without") != std::string::npos) continue;  // a GL-less build stops there
        EXPECT_NE(r.err.find(expand(c.message, dir_)), std::string::npos) << args << "\n" << r.err;
        EXPECT_FALSE(std::filesystem::exists(path("d.exr"))) << args;
    }
}

// Writing into a folder that cannot take files: exit 2 naming the file, nothing left behind.
TEST_F(ExrCli, UnwritableDumpOutputExitsWith2) {
    for (const std::string& out : {std::string("/proc/ff-dump.exr"), path("no/such/dir/d.exr")}) {
        const auto r = ff("dump builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --resolution 8 --output " + out);
        FF_SKIP_WITHOUT_GL(r);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find(out + ": cannot write"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}

TEST_F(ExrCli, HelpAndVersionNameTheExrLayer) {
    const auto top = ff("--help");
    for (const char* cmd : {"dump", "reduce"}) EXPECT_NE(top.out.find(cmd), std::string::npos) << cmd;
    const auto c = ff("compute --help");
    for (const char* opt : {"--dump-item-buffers", "--dump-receivers", "receiver 0 only"})
        EXPECT_NE(c.out.find(opt), std::string::npos) << opt;
    const auto d = ff("dump --help");
    for (const char* opt : {"--at", "--normal", "--method", "--resolution", "--output", "--plane-extent", "--delta"})
        EXPECT_NE(d.out.find(opt), std::string::npos) << opt;
    const auto v = ff("--version");
    EXPECT_NE(v.out.find("exr: OpenEXR " + openExrVersion()), std::string::npos) << v.out;
}

}  // namespace
}  // namespace ff
