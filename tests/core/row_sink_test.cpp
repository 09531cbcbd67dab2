// The method seam (core/matrix_method.h, core/row_sink.h): the sinks keep or reduce the rows they are
// given exactly as the whole-matrix functions do, and MatrixMethod::run applies the scene's meaning
// once and pushes the rows asked for.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/coincidence.h"
#include "core/matrix_method.h"
#include "core/row_sink.h"
#include "core/scene.h"

namespace ff {
namespace {

using Quad = std::array<Vec3, 4>;

Quad rect(double x0, double y0, double x1, double y1, double z, bool up) {
    Quad q{Vec3{x0, y0, z}, Vec3{x1, y0, z}, Vec3{x1, y1, z}, Vec3{x0, y1, z}};
    if (!up) std::swap(q[1], q[3]);
    return q;
}

// Two facing plates, the lower one with a window (a subsurface) in it: surfaces floor, window, ceiling.
Scene plates() {
    SceneBuilder b("plates");
    const int floor = b.surface("floor"), window = b.surface("window"), ceiling = b.surface("ceiling");
    const auto add = [&](const Quad& q, int s) {
        std::vector<int> ids;
        for (const Vec3& v : q) ids.push_back(b.addVertex(v));
        b.addPatch(ids, s);
    };
    add(rect(0, 0, 1, 1, 0, true), floor);
    add(rect(0.25, 0.25, 0.5, 0.5, 0, true), window);
    add(rect(0, 0, 0.5, 1, 1, false), ceiling);
    add(rect(0.5, 0, 1, 1, 1, false), ceiling);
    return b.build();
}

Matrix exactMatrix(const Scene& s) {
    PairOptions o;
    o.method = PairMethod::Exact;
    o.threads = 1;
    return computePairMatrix(s, o);
}

// A method whose matrix is given: the seam's own behaviour, without a method's.
class GivenMethod final : public MatrixMethod {
public:
    GivenMethod(Matrix f, Matrix errors) : f_(std::move(f)), errors_(std::move(errors)) {}

protected:
    std::string name() const override { return "given"; }
    MethodMatrix compute(const Scene&) override {
        MethodMatrix m;
        m.f = f_;
        m.errors = errors_;
        report_.warnings.push_back("computed");
        return m;
    }

private:
    Matrix f_, errors_;
};

void putAll(RowSink& sink, const Scene& s, const Matrix& f) {
    sink.begin(s, false);
    for (size_t i = 0; i < f.n; ++i) sink.put(RowView{i, {}, f.row(i), {}});
    sink.end();
}

TEST(RowSinks, DenseAndSparseKeepEveryRowBitForBit) {
    const Scene s = plates();
    ASSERT_EQ(s.coincidence.subsurfaces, 1u);
    const Matrix f = exactMatrix(s);
    DenseSink dense;
    SparseSink sparse;
    TeeSink both({&dense, &sparse});
    putAll(both, s, f);
    EXPECT_EQ(dense.f.values, f.values);
    ASSERT_EQ(sparse.f.n, f.n);
    const Matrix back = toDense(sparse.f);
    EXPECT_EQ(back.values, f.values);
    size_t nonzeros = 0;
    for (double v : f.values) nonzeros += v != 0.0;
    EXPECT_EQ(sparse.f.nonzeros(), nonzeros);  // a dense row's zeros are not stored
}

TEST(RowSinks, SparseRowsNotPushedAreEmpty) {
    const Scene s = plates();
    SparseSink sparse;
    sparse.begin(s, false);
    const std::vector<uint32_t> cols{2, 3};
    const std::vector<double> vals{0.25, 0.0};  // a stored zero of a sparse row is kept as given
    sparse.put(RowView{1, cols, vals, {}});
    sparse.end();
    EXPECT_EQ(sparse.f.rowStart, (std::vector<size_t>{0, 0, 2, 2, 2}));
    EXPECT_EQ(sparse.f.column, cols);
    EXPECT_EQ(sparse.f.at(1, 2), 0.25);
}

TEST(RowSinks, PerSurfaceIsGroupMatrixWithSeparatedAreas) {
    const Scene s = plates();
    Matrix f = exactMatrix(s);
    applySceneMeaning(f, s, BaseColumns::Whole);
    SurfaceSink surfaces;
    putAll(surfaces, s, f);
    const std::vector<double> areas = separatedAreas(s);
    std::vector<int> group;
    for (const Patch& p : s.patches) group.push_back(p.surface);
    const Matrix g = groupMatrix(f, areas, group, s.surfaces.size());
    EXPECT_EQ(surfaces.f.values, g.values);  // the same sums in the same order
    // The floor's area is its net part: 1 - 1/16.
    EXPECT_DOUBLE_EQ(surfaces.areas[0], 1.0 - 0.0625);
    EXPECT_DOUBLE_EQ(surfaces.areas[2], 1.0);
}

TEST(RowSinks, RowSumsAndTheKeptRowAsMatrixStatsSeesThem) {
    const Scene s = plates();
    const Matrix f = exactMatrix(s);
    RowSumSink sums(2);
    putAll(sums, s, f);
    const MatrixStats stats = matrixStats(f, separatedAreas(s));
    ASSERT_EQ(sums.sums.size(), f.n);
    for (size_t i = 0; i < f.n; ++i) {
        double sum = 0.0;
        for (size_t j = 0; j < f.n; ++j) sum += f(i, j);
        EXPECT_EQ(sums.sums[i], sum) << "row " << i;  // the same terms in the same order
    }
    EXPECT_EQ(*std::min_element(sums.sums.begin(), sums.sums.end()), stats.minRowSum);
    EXPECT_EQ(sums.kept, std::vector<double>(f.row(2).begin(), f.row(2).end()));
    // Sparse rows, and no kept row.
    RowSumSink sparseSums;
    sparseSums.begin(s, false);
    const std::vector<uint32_t> cols{0, 3};
    const std::vector<double> vals{0.25, 0.5};
    sparseSums.put(RowView{1, cols, vals, {}});
    EXPECT_EQ(sparseSums.sums, (std::vector<double>{0.0, 0.75, 0.0, 0.0}));
    EXPECT_TRUE(sparseSums.kept.empty());
}

TEST(MatrixMethodRun, AppliesTheSceneMeaningOnceAndPushesTheRowsAsked) {
    const Scene s = plates();
    const Matrix raw = exactMatrix(s);
    Matrix errors(raw.n);
    for (double& e : errors.values) e = 1e-6;
    Matrix expected = raw;
    applySceneMeaning(expected, s, BaseColumns::Whole);
    Matrix expectedErrors = errors;
    separateErrorBounds(expectedErrors, s, BaseColumns::Whole);
    ASSERT_NE(expected.values, raw.values);  // the separation changes the floor's row and column

    GivenMethod m(raw, errors);
    DenseSink all;
    m.run(s, all);
    EXPECT_EQ(all.f.values, expected.values);
    EXPECT_EQ(all.errors.values, expectedErrors.values);
    EXPECT_EQ(m.report().method, "given");
    EXPECT_EQ(m.report().warnings, std::vector<std::string>{"computed"});

    // Rows 1 and 2 only: the others stay zero, and the report starts afresh.
    DenseSink some;
    m.run(s, some, RowRange{1, 3});
    EXPECT_EQ(m.report().warnings.size(), 1u);
    for (size_t i = 0; i < s.patches.size(); ++i)
        for (size_t j = 0; j < s.patches.size(); ++j)
            EXPECT_EQ(some.f(i, j), i == 1 || i == 2 ? expected(i, j) : 0.0) << i << "," << j;
}

}  // namespace
}  // namespace ff
