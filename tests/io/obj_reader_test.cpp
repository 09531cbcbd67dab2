// OBJ reader: the fixtures in tests/data/obj (valid) and tests/data/bad (one per failure, named after
// it).
#include "io/obj_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace ff {
namespace {

const std::string kData = FF_TEST_DATA_DIR;

std::vector<std::string> surfaceOfEachPatch(const Scene& s) {
    std::vector<std::string> names;
    for (const Patch& p : s.patches) names.push_back(s.surfaces[static_cast<size_t>(p.surface)]);
    return names;
}

Vec3 absolute(const Scene& s, const Vec3& relative) { return s.origin + relative; }

// ---- valid files --------------------------------------------------------------------------------

TEST(ObjReader, LabelsFromOAndG) {
    const Scene s = readObj(kData + "/obj/labels.obj");
    EXPECT_EQ(s.source, kData + "/obj/labels.obj");
    ASSERT_EQ(s.patches.size(), 5u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"default", "box", "left wall"}));
    EXPECT_EQ(surfaceOfEachPatch(s),
              (std::vector<std::string>{"default", "box", "left wall", "left wall", "box"}));
    std::vector<int> lines;
    for (const Patch& p : s.patches) lines.push_back(p.line);
    EXPECT_EQ(lines, (std::vector<int>{14, 17, 19, 20, 24}));
    // OBJ vertex k is scene vertex k-1, whatever the i/t/n form.
    EXPECT_EQ(s.patches[1].vertexIds, (std::vector<int>{0, 2, 3}));
    EXPECT_EQ(s.patches[2].vertexIds, (std::vector<int>{0, 4, 5}));
    EXPECT_EQ(s.patches[3].vertexIds, (std::vector<int>{1, 0, 4}));
    EXPECT_EQ(s.vertices.size(), 6u);
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_NEAR(length(s.patches[2].normal - Vec3(0, 1, 0)), 0.0, 1e-15);
    EXPECT_DOUBLE_EQ(s.patches[0].area, 0.5);
    // Origin: the centre of the bounding box of the used vertices.
    EXPECT_EQ(s.origin, Vec3(0.5, 0.5, 0.5));
    EXPECT_EQ(absolute(s, s.patches[0].vertices[1]), Vec3(1, 0, 0));
}

TEST(ObjReader, ConcaveLShapedHexagon) {
    const Scene s = readObj(kData + "/obj/concave_l.obj");
    ASSERT_EQ(s.patches.size(), 1u);
    const Patch& p = s.patches[0];
    EXPECT_EQ(p.vertices.size(), 6u);
    EXPECT_DOUBLE_EQ(p.area, 3.0);
    EXPECT_EQ(p.normal, Vec3(0, 0, 1));
    const Vec3 c = absolute(s, p.centroid);
    EXPECT_NEAR(c.x, 2.5 / 3, 1e-15);
    EXPECT_NEAR(c.y, 2.5 / 3, 1e-15);
    EXPECT_EQ(c.z, 0.5);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"default"}));
}

TEST(ObjReader, NegativeIndicesCountBack) {
    const Scene s = readObj(kData + "/obj/negative_indices.obj");
    ASSERT_EQ(s.patches.size(), 3u);
    EXPECT_EQ(s.patches[0].vertexIds, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(s.patches[1].vertexIds, (std::vector<int>{0, 2, 3}));
    EXPECT_EQ(s.patches[2].vertexIds, (std::vector<int>{0, 1, 3}));
}

TEST(ObjReader, CrlfTrailingBlanksAndContinuation) {
    const Scene s = readObj(kData + "/obj/crlf.obj");
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"quad"}));
    EXPECT_EQ(s.patches[0].vertexIds, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(s.patches[0].line, 7);   // the continued statement's first line
    EXPECT_EQ(s.patches[1].line, 10);  // no newline at the end of the file
    EXPECT_DOUBLE_EQ(s.patches[0].area, 1.0);
}

TEST(ObjReader, FromAStream) {
    std::istringstream in("\xEF\xBB\xBFv 0 0 0\nv +1 0 0 1\nv 1 1 0 0.5 0.5 0.5\nf 1 2 3\n");
    const Scene s = parseObj(in, "memory");
    EXPECT_EQ(s.source, "memory");
    ASSERT_EQ(s.patches.size(), 1u);
    EXPECT_DOUBLE_EQ(s.patches[0].area, 0.5);
}

TEST(ObjReader, FarFromTheOriginKeepsDigits) {
    std::istringstream in("v 1000000 0 0\nv 1000000.001 0 0\nv 1000000 0.001 0\nf 1 2 3\n");
    const Scene s = parseObj(in, "far");
    EXPECT_NEAR(s.patches[0].area, 0.5e-6, 1e-12);  // 1000000.001 is not exact
    EXPECT_NEAR(s.origin.x, 1000000.0005, 1e-9);
}

// ---- exporters' habits ---------------------------------------------------------------------------

const char* const kTwoTriangles = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

Scene parseText(const std::string& text) {
    std::istringstream in(text);
    return parseObj(in, "memory");
}

// Negative indices count back from the last vertex defined so far, each face at its own line.
TEST(ObjReader, NegativeIndicesAfterMoreVertices) {
    const Scene s = parseText(std::string(kTwoTriangles) + "f -4 -3 -2\nv 2 0 0\nf -4 -1 -3\n");
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.patches[0].vertexIds, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(s.patches[1].vertexIds, (std::vector<int>{1, 4, 2}));
}

TEST(ObjReader, UsemtlNamesSurfacesWithoutGroups) {
    const Scene s = parseText(std::string(kTwoTriangles) +
                              "f 1 2 3\nusemtl white\nf 1 3 4\nusemtl red paint\nf 1 2 4\nusemtl white\nf 2 3 4\n");
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"default", "white", "red paint"}));
    EXPECT_EQ(surfaceOfEachPatch(s), (std::vector<std::string>{"default", "white", "red paint", "white"}));
}

// o/g take precedence over usemtl wherever they come in the file, even after the first faces.
TEST(ObjReader, GroupsOverMaterials) {
    const Scene s = parseText(std::string(kTwoTriangles) +
                              "usemtl white\nf 1 2 3\nusemtl red\nf 1 3 4\ng wall\nusemtl white\nf 1 2 4\n");
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"default", "wall"}));
    EXPECT_EQ(surfaceOfEachPatch(s), (std::vector<std::string>{"default", "default", "wall"}));
    const Scene o = parseText(std::string(kTwoTriangles) + "o box\nusemtl white\nf 1 2 3\nusemtl red\nf 1 3 4\n");
    EXPECT_EQ(o.surfaces, (std::vector<std::string>{"box"}));
}

TEST(ObjReader, GroupNamesSurfaces) {
    const Scene s = parseText(std::string(kTwoTriangles) + "g left wall\nf 1 2 3\ng\nf 1 3 4\no left wall\nf 1 2 4\n");
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"left wall", "default"}));
    EXPECT_EQ(surfaceOfEachPatch(s), (std::vector<std::string>{"left wall", "default", "left wall"}));
}

// Texture coordinates, normals, smoothing groups and polylines are read past; faces may reference vt/vn.
TEST(ObjReader, VtVnSAndLAreAccepted) {
    const Scene s = parseText(std::string(kTwoTriangles) +
                              "vt 0 0\nvt 1 0 0\nvn 0 0 1\ns 1\ns off\nl 1 2 3\nl 1/1 2/2\n"
                              "f 1/1/1 2/2/1 3/1/1\nf 1//1 3//1 4//1\nf -4/-2 -3/-1 -1/-2\n");
    ASSERT_EQ(s.patches.size(), 3u);
    EXPECT_EQ(s.patches[2].vertexIds, (std::vector<int>{0, 1, 3}));
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"default"}));
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
}

// ---- malformed files: one fixture per failure ---------------------------------------------------

struct BadFile {
    std::string name;     // under tests/data/bad
    int line;             // expected line (0: the whole file)
    std::string problem;  // a substring of the message
};

class ObjReaderRejects : public testing::TestWithParam<BadFile> {};

// Read with strict planarity, which only the non-planar fixture needs (by default it is projected:
// ObjReader.NonPlanarIsProjectedByDefault).
TEST_P(ObjReaderRejects, NamesFileLineAndProblem) {
    const BadFile& c = GetParam();
    const std::string path = kData + "/bad/" + c.name;
    ReadOptions strict;  // nonplanar.obj: by default a non-planar polygon is projected with a warning
    strict.strictPlanarity = true;
    try {
        readObj(path, strict);
        FAIL() << path << " was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.line(), c.line) << what;
        const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
        EXPECT_EQ(what.rfind(where, 0), 0u) << what;
        EXPECT_NE(e.message().find(c.problem), std::string::npos) << what;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Bad, ObjReaderRejects,
    testing::Values(
        BadFile{"does_not_exist.obj", 0, "cannot open file: No such file or directory"},
        BadFile{"no_patches.obj", 0, "scene has no patches"}, BadFile{"empty.obj", 0, "scene has no patches"},
        BadFile{"malformed_face_vertex.obj", 5,
                "malformed face vertex '2/1/1/1' (expected i, i/t, i/t/n or i//n)"},
        BadFile{"bad_index.obj", 5, "expected an integer index, got 'two'"},
        BadFile{"bad_number.obj", 3, "expected a number, got 'abc'"},
        BadFile{"too_few_coordinates.obj", 3, "too few coordinates: 'v' needs x y z, got 2 numbers"},
        BadFile{"too_many_coordinates.obj", 3, "'v' takes x y z [w] (or x y z r g b), got 5 numbers"},
        BadFile{"index_out_of_range.obj", 5, "vertex index 4 is out of range (3 vertices defined so far)"},
        BadFile{"negative_index_out_of_range.obj", 5,
                "vertex index -4 is out of range (3 vertices defined so far)"},
        BadFile{"index_zero.obj", 5, "vertex index 0 in '0' is invalid: OBJ indices start at 1"},
        BadFile{"face_two_vertices.obj", 5, "face has 2 vertices; at least 3 are needed"},
        BadFile{"nan.obj", 3, "coordinate 'nan' is NaN"},
        BadFile{"inf.obj", 3, "coordinate '-inf' is infinite"},
        BadFile{"overflow.obj", 3, "number '1e400' is too large for a double"},
        BadFile{"zero_area.obj", 6, "zero area"},
        BadFile{"repeated_vertex.obj", 6, "repeated vertex: vertices 2 and 4 are the same point"},
        BadFile{"nonplanar.obj", 7, "non-planar polygon: vertex 4 of 5 is 0.00799982 from the plane"},
        BadFile{"bowtie.obj", 6, "self-intersecting polygon: edge 1-2 crosses edge 3-4"},
        BadFile{"foldback.obj", 6, "self-intersecting polygon: edges 1-2 and 2-3 fold back onto each other"},
        BadFile{"unknown_keyword.obj", 5, "unknown OBJ keyword 'vertex'"},
        BadFile{"freeform.obj", 5,
                "unsupported OBJ keyword 'cstype': free-form curves and surfaces are not supported"}),
    [](const testing::TestParamInfo<BadFile>& p) {
        std::string n = p.param.name.substr(0, p.param.name.find('.'));
        return n;
    });

TEST(ObjReader, NonPlanarMessageStatesTheTolerance) {
    ReadOptions strict;
    strict.strictPlanarity = true;
    try {
        readObj(kData + "/bad/nonplanar.obj", strict);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(e.message().find("(tolerance 1e-06 of the polygon's size"), std::string::npos) << e.what();
    }
}

TEST(ObjReader, NonPlanarIsProjectedByDefault) {
    const std::string path = kData + "/bad/nonplanar.obj";
    const Scene s = readObj(path);
    ASSERT_EQ(s.patches.size(), 1u);
    ASSERT_EQ(s.warnings.size(), 1u);
    const std::string start = path + ":7: non-planar polygon: vertex 4 of 5 is 0.00799982 from its best-fit plane";
    EXPECT_EQ(s.warnings[0].rfind(start, 0), 0u) << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("projected onto that plane"), std::string::npos) << s.warnings[0];
}

TEST(ObjReader, DirectoryIsNotAFile) {
    try {
        readObj(kData);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), kData + ": cannot open file: it is a directory");
    }
}

TEST(ObjReader, StreamErrorsNameTheSource) {
    std::istringstream in("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3/x\n");
    try {
        parseObj(in, "memory");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "memory:4: expected an integer index, got 'x' in face vertex '3/x'");
    }
}

TEST(ObjReader, EmptyTexturePartNeedsANormal) {
    std::istringstream in("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3/\n");
    try {
        parseObj(in, "memory");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "memory:4: malformed face vertex '3/' (expected i, i/t, i/t/n or i//n)");
    }
}

}  // namespace
}  // namespace ff
