// builtin:canyon against closed forms: the floor's sky view factor from the exact matrix, against the
// finite canyon's Howell C-14 value and the infinitely long canyon's 2D crossed-strings value.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "analytic/catalogue.h"
#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "core/matrix.h"

namespace ff {
namespace {

// The floor's view factor to the sky: 1 - Σ_j F_ij over every patch j (the walls; the floor's own
// patches are coplanar and exchange nothing), area-weighted over the floor's patches i.
double floorSkyFactor(const std::string& spec) {
    const Scene s = makeBuiltinScene(spec);
    PairOptions o;
    o.method = PairMethod::Exact;
    const Matrix f = computePairMatrix(s, o);
    double area = 0.0, sky = 0.0;
    for (size_t i = 0; i < s.patches.size(); ++i) {
        if (s.surfaces[static_cast<size_t>(s.patches[i].surface)] != "floor") continue;
        double row = 0.0;
        for (size_t j = 0; j < f.n; ++j) row += f(i, j);
        area += s.patches[i].area;
        sky += s.patches[i].area * (1.0 - row);
    }
    return sky / area;
}

std::string canyon(double h, double l, int n) {
    std::ostringstream spec;
    spec << "builtin:canyon?h=" << h << "&w=1&l=" << l << "&n=" << n;
    return spec.str();
}

// 2D crossed strings, W = 1: F_floor->wall = (W + H - sqrt(W^2 + H^2)) / (2W) for each wall.
double skyOfInfiniteCanyon(double h) {
    return 1.0 - 2.0 * (1.0 + h - std::sqrt(1.0 + h * h)) / 2.0;
}

class Canyon : public testing::TestWithParam<double> {};

// Facets 10 long along a 200-long canyon (20 per length), 1 wide or high.
TEST_P(Canyon, FloorSkyFactorIsTheCrossedStringsValueUpToEndEffects) {
    const double h = GetParam(), w = 1.0;
    const double sky200 = floorSkyFactor(canyon(h, 200.0, 20)), sky400 = floorSkyFactor(canyon(h, 400.0, 40));
    const double sky2d = skyOfInfiniteCanyon(h);
    EXPECT_NEAR(sky2d, std::sqrt(1.0 + h * h / (w * w)) - h / w, 1e-15);

    // The finite canyon exactly: the floor (w x l) and each wall (h x l) share an edge of length l
    // (Howell C-14). The exact matrix sums 20 x 20 facet pairs per wall to it.
    EXPECT_NEAR(sky200, 1.0 - 2.0 * catalogue::perpendicularSharedEdge(w, h, 200.0), 1e-13);
    EXPECT_NEAR(sky400, 1.0 - 2.0 * catalogue::perpendicularSharedEdge(w, h, 400.0), 1e-13);

    // End effects. Each point's view of an infinitely long wall is the 2D value; what a floor point
    // misses of it lies beyond an end of the canyon and is seen through that end's opening E (w x h).
    // So the missed part, area-weighted, is at most 2 A_E F_{E->floor} / A_floor <= 2 w h (1/2) / (w l)
    // = h / l (F_{E->floor} <= 1/2: the floor lies below E's horizon, the lower half of its
    // hemisphere), and the sky factor exceeds the 2D value by 0 to h/l: 0.005 (h = 1), 0.01 (h = 2).
    // Measured: 0.2206 / l (h = 1) and 0.3982 / l (h = 2).
    for (const auto& [sky, l] : {std::pair{sky200, 200.0}, std::pair{sky400, 400.0}}) {
        EXPECT_GT(sky - sky2d, 0.0) << l;
        EXPECT_LT(sky - sky2d, h / l) << l;
        EXPECT_NEAR((sky - sky2d) * l, h == 1.0 ? 0.2206 : 0.3982, 1e-4) << l;
    }
    // The missed view of a floor point at distance x from an end falls like 1/x^3, so the excess is
    // c / l + O(1 / l^3) and the extrapolation 2 sky(2l) - sky(l) removes the 1 / l term: it meets
    // the 2D value to 5e-9 (h = 1) and 2e-8 (h = 2); 1e-7 allows for the O(1 / l^3) rest.
    EXPECT_NEAR(2.0 * sky400 - sky200, sky2d, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Builtin, Canyon, testing::Values(1.0, 2.0),
                         [](const testing::TestParamInfo<double>& p) { return std::string(p.param == 1.0 ? "h1" : "h2"); });

}  // namespace
}  // namespace ff
