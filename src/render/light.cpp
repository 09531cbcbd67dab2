#include "render/light.h"

#include <algorithm>
#include <cmath>

#include "core/coincidence.h"
#include "core/error.h"

namespace ff {

SceneLight solveSceneLight(const Matrix& f, const Scene& scene, const PatchMaterials& materials, LinearSolver solver) {
    const size_t n = scene.patches.size();
    FF_CHECK(f.n, ==, n);
    FF_CHECK(materials.reflectance.size(), ==, n);
    const std::vector<double> areas = separatedAreas(scene);
    LightProblem problem;
    for (size_t i = 0; i < n; ++i) problem.exchanges.push_back(!scene.patches[i].obstruction && areas[i] > 0.0);
    SceneLight light;
    light.radiosity.assign(n, Rgb{0.0});
    for (int c = 0; c < 3; ++c) {
        problem.reflectance.clear();
        problem.emission.clear();
        for (size_t i = 0; i < n; ++i) {
            problem.reflectance.push_back(materials.reflectance[i][c]);
            problem.emission.push_back(materials.emission[i][c]);
        }
        const LightSolution s = solveLight(f, problem, solver);
        for (size_t i = 0; i < n; ++i) light.radiosity[i][c] = s.radiosity[i];
        light.solver = s.solver;
        light.iterations += s.iterations;
        light.residual = std::max(light.residual, s.residual);
        light.maxRowSum = s.maxRowSum;
        for (const std::string& w : s.warnings)
            if (std::find(light.warnings.begin(), light.warnings.end(), w) == light.warnings.end())
                light.warnings.push_back(w);
    }
    return light;
}

LightDifference lightDifference(const SceneLight& a, const SceneLight& b, const Scene& scene) {
    const size_t n = scene.patches.size();
    FF_CHECK(a.radiosity.size(), ==, n);
    FF_CHECK(b.radiosity.size(), ==, n);
    const std::vector<double> areas = separatedAreas(scene);
    double area = 0.0, mean = 0.0;
    for (size_t i = 0; i < n; ++i) {
        if (scene.patches[i].obstruction || areas[i] <= 0.0) continue;
        area += areas[i];
        mean += areas[i] * luminance(a.radiosity[i]);
    }
    LightDifference d;
    if (area <= 0.0 || mean <= 0.0) return d;
    mean /= area;
    double sumSquares = 0.0;
    for (size_t i = 0; i < n; ++i) {
        if (scene.patches[i].obstruction || areas[i] <= 0.0) continue;
        const double e = std::abs(luminance(a.radiosity[i] - b.radiosity[i])) / mean;
        d.max = std::max(d.max, e);
        sumSquares += areas[i] * e * e;
    }
    d.rms = std::sqrt(sumSquares / area);
    return d;
}

}  // namespace ff
