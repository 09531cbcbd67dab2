// The study's suites (study.h's studySuiteScenes) and the sweep each scene runs (study_internal.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "study/study_internal.h"

namespace ff {

using study_internal::Sweep;

namespace {

const std::vector<std::string>& stiffScenes() {
    static const std::vector<std::string> scenes = {
        // touching or nearly touching: gap/size 1e-1 .. 1e-8, and the shared edge
        "builtin:perpendicular-squares?gap=1e-1", "builtin:perpendicular-squares?gap=1e-4",
        "builtin:perpendicular-squares?gap=1e-8", "builtin:perpendicular-squares?gap=0",
        // nearly closed hinge (shared edge, 1 degree)
        "builtin:hinge?angle=1",
        // grazing, nearly coplanar: angle = 180 deg - 1e-3 rad, - 1e-6 rad, - 1e-9 rad
        "builtin:hinge?angle=179.94270422048791", "builtin:hinge?angle=179.99994270422049",
        "builtin:hinge?angle=179.99999994270422",
        // aspect ratios 1e3 and 1e4
        "builtin:parallel-squares?a=1e3&b=1&d=1", "builtin:parallel-squares?a=1e4&b=1&d=1",
        // tiny far, huge close
        "builtin:parallel-squares?a=1e-6&d=1e3", "builtin:parallel-squares?a=1e3&d=1e-3",
        // translated closed room: the float limits of the GL path
        "builtin:cube?n=2&tx=1e3", "builtin:cube?n=2&tx=1e5", "builtin:cube?n=2&tx=1e7",
        // many small patches around each receiver
        "builtin:cube?n=8",
        // many small patches around one receiver: a 0.1 square under a 2 x 2 ceiling of 32 x 32 tiles
        "data/receiver_under_grid.obj",
        // a patch partly behind the receivers' plane (a wall leaning through the floor's plane)
        "data/wall_through_floor.obj",
        // receivers on edges: the vertices rule (stiffVertexReceivers) where patches share an edge at 60
        // and 90 degrees
        "builtin:hinge?angle=60",
        // a scene from a file with coordinates ~1e6 (re-centred by the reader): builtin:cube?n=2 there
        "data/cube_at_1e6.obj"};
    return scenes;
}

// Stiff scenes whose point methods also run with the vertices rule: receivers at the patches' corners,
// on the edges they share with their neighbours (nudged 1e-3 of the way into their patch, receivers.h).
bool stiffVertexReceivers(const std::string& scene) {
    return scene == "builtin:hinge?angle=60" || scene == "builtin:perpendicular-squares?gap=0";
}

Sweep stiffSweep() {
    Sweep s;
    s.orders = {4, 16};
    s.resolutions = {64, 256};
    s.planeExtents = {10.0};
    s.projectionReceivers = {"gauss:2"};
    s.rays = {1000, 10000};
    s.adaptiveTolerances.clear();  // not part of the stiff study (its own tests cover those pairs)
    return s;
}

// Where patches may hide one another: the receiver rule's error is what dominates the point methods
// (visibility makes the integrand jump across a patch), so gauss:4 and gauss:8 join, Monte Carlo's only
// up to 1e4 rays (1e3 in the quick suite; the study's time), the single plane keeps its default extent only, and
// contour+visibility runs K = 2..32 (its K = 32 is the reference's cross-check).
Sweep occludedSweep(Sweep s, bool quick) {
    std::vector<std::string> rules;
    for (const std::string& r : s.projectionReceivers)
        if (r != "centroid") rules.push_back(r);
    for (const char* r : {"gauss:4", "gauss:8"})
        if (std::find(rules.begin(), rules.end(), r) == rules.end()) rules.push_back(r);
    s.projectionReceivers = rules;
    s.planeExtents = {10.0};
    const int most = quick ? 1000 : 10000;  // the quick suite is the CI test: its time counts
    s.rayReceivers = {{"gauss:2", 1 << 30}, {"gauss:4", most}, {"gauss:8", most}};
    s.visibilitySamples = {2, 4, 8, 16, 32};
    return s;
}

}  // namespace

namespace study_internal {

std::string studySceneSource(const std::string& spec) {
    if (!spec.starts_with("data/") || std::filesystem::exists(spec)) return spec;
    return std::string(FF_DATA_DIR) + spec.substr(4);
}

Sweep suiteSweep(const std::string& suite) {
    Sweep s;
    if (suite == "quick") {
        s.adaptiveTolerances = {1e-2, 1e-3, 1e-4};
        s.resolutions = {16, 32, 64, 128};
        s.planeExtents = {10.0};
        s.projectionReceivers = {"gauss:2"};
        s.rays = {100, 1000, 10000};
    } else {
        s.resolutions = {16, 32, 64, 128, 256, 512};
        s.planeExtents = {10.0, 3.0};
        s.projectionReceivers = {"gauss:2", "centroid"};
        s.rays = {100, 1000, 10000, 100000};
    }
    return s;
}

Sweep sceneSweep(const std::string& suite, const std::string& spec, bool mayOcclude, const Sweep& suiteSweepOf) {
    Sweep sweep = mayOcclude ? occludedSweep(suite == "stiff" || isStiffStudyScene(spec) ? stiffSweep() : suiteSweepOf,
                                             suite == "quick")
                  : suite == "stiff" || isStiffStudyScene(spec) ? stiffSweep()
                                                                : suiteSweepOf;
    if (isStiffStudyScene(spec) && stiffVertexReceivers(spec)) {
        sweep.projectionReceivers.push_back("vertices");
        sweep.rayReceivers.push_back({"vertices", 1 << 30});
    }
    return sweep;
}

}  // namespace study_internal

bool isStiffStudyScene(const std::string& scene) {
    const std::vector<std::string>& s = stiffScenes();
    return std::find(s.begin(), s.end(), scene) != s.end();
}

std::vector<std::string> studySuiteScenes(const std::string& suite) {
    // The blocker oracle is the occluded scene of the quick suite (3 patches; its reference has a
    // closed form to check against), the Cornell box with its two blocks the default suite's furniture.
    std::vector<std::string> scenes = {"builtin:cube?n=2", "builtin:perpendicular-squares",
                                       "builtin:parallel-squares?d=0.5", "builtin:blocker?h=0.4&z=1.5"};
    if (suite == "quick") return scenes;
    if (suite == "stiff") return stiffScenes();
    if (suite == "default" || suite == "all") {
        scenes.insert(scenes.end(), {"builtin:cornell?n=3", "builtin:hinge?angle=120", "builtin:cube?n=4",
                                     "builtin:cornell?n=2&blocks=1"});
        if (suite == "all") scenes.insert(scenes.end(), stiffScenes().begin(), stiffScenes().end());
        return scenes;
    }
    std::string message = "expected quick, default, stiff or all, got '";
    message += suite;
    message += "'";
    throw InputError::ofParameter("suite", message);
}

namespace study_internal {

std::vector<SweepRun> sweepRuns(const Sweep& sweep) {
    const std::vector<std::string> built = builtMethods();
    const auto has = [&](const std::string& m) { return std::find(built.begin(), built.end(), m) != built.end(); };
    std::vector<SweepRun> runs;
    const auto add = [&](const std::string& name, double parameter, const std::string& receivers, MethodSpec spec,
                         int seeds = 1) {
        runs.push_back(SweepRun{name, parameter, receivers, std::move(spec), seeds});
    };
    for (const std::string m : {"quadrature", "contour"}) {
        for (int order : sweep.orders) {
            MethodSpec s;
            s.method = m;
            s.order = order;
            add(m, order, "", s);
        }
    }
    // adaptive's parameter is the tolerance asked of each entry.
    for (double tolerance : sweep.adaptiveTolerances) {
        MethodSpec s;
        s.method = "adaptive";
        s.tolerance = tolerance;
        add("adaptive", tolerance, "", s);
    }
    if (has("contour+visibility")) {
        for (int k : sweep.visibilitySamples) {
            MethodSpec s;
            s.method = "contour+visibility";
            s.visibilitySamples = k;
            add("contour+visibility", k, "", s);
        }
    }
    if (has("hemicube")) {
        for (const std::string& rule : sweep.projectionReceivers) {
            std::vector<std::pair<std::string, double>> variants{{"hemicube", 0.0}};
            for (double a : sweep.planeExtents) variants.push_back({"plane", a});
            for (const auto& [method, extent] : variants) {
                for (int n : sweep.resolutions) {
                    MethodSpec s;
                    s.method = method;
                    s.resolution = n;
                    s.receivers = rule;
                    std::string name = method;
                    if (method == "plane") {
                        s.planeExtent = extent;
                        char text[32];
                        std::snprintf(text, sizeof text, "plane(a=%g)", extent);
                        name = text;
                    }
                    add(name, n, rule, s);
                }
            }
        }
    }
    if (has("montecarlo")) {
        for (const auto& [rule, maxRays] : sweep.rayReceivers) {
            for (int n : sweep.rays) {
                if (n > maxRays) continue;
                MethodSpec s;
                s.method = "montecarlo";
                s.rays = n;
                s.receivers = rule;
                s.sampling = "jittered";
                add("montecarlo", n, rule, s, int(kMonteCarloSeeds));
            }
        }
    }
    for (double tolerance : kAutoTolerances) {
        MethodSpec s;
        s.method = "auto";
        s.tolerance = tolerance;
        add("auto", tolerance, "", s);
    }
    return runs;
}

}  // namespace study_internal

}  // namespace ff
