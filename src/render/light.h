// The light of a scene: B = E + ρ F B (solve/radiosity.h, solveLight) once per colour channel over the
// factors of its patches.
#pragma once
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/scene.h"
#include "render/materials.h"
#include "solve/radiosity.h"

namespace ff {

struct SceneLight {
    std::vector<Rgb> radiosity;  // per patch; 0 for patches that take no part (obstruction-only, no net area)
    std::string solver;
    size_t iterations = 0;  // summed over the channels
    double residual = 0.0;  // the largest channel's
    double maxRowSum = 0.0;
    std::vector<std::string> warnings;  // each once
};

SceneLight solveSceneLight(const Matrix& f, const Scene& scene, const PatchMaterials& materials,
                           LinearSolver solver = LinearSolver::Auto);

// How two solutions of one scene differ: per patch that takes part, the luminance of B_a − B_b over the
// area-weighted mean luminance of B_a; the largest and the area-weighted root mean square.
struct LightDifference {
    double max = 0.0, rms = 0.0;
};
LightDifference lightDifference(const SceneLight& a, const SceneLight& b, const Scene& scene);

}  // namespace ff
