// The report of a compute run (README "--report"): what the command line writes as JSON and the
// Python module returns as a dict, from the same facts. The command line adds what only it has
// (output paths, streaming, MPI, timings of its own stages).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/matrix_method.h"
#include "core/scene.h"
#include "core/truncation.h"

namespace ff {

// The report's "scene" object: source, patch count, surfaces, origin, total area.
nlohmann::json sceneJson(const Scene& scene);
// What core/coincidence.h found and what it means.
nlohmann::json coincidenceJson(const Scene& scene);

// What a run found beside its method's own report.
struct RunFacts {
    MatrixStats stats;
    bool reciprocityChecked = true;  // false: reciprocity_error is null (streamed rows, transposes not kept)
    bool occlusionChecked = false;   // sceneMayOcclude ran ...
    bool mayOcclude = false;         // ... and what it said
    std::vector<std::string> warnings;  // the reader's, the method's and the run's, in that order
};

// The method's fragment with formfactor_version, command ("compute"), scene, method, parameters,
// visibility, occlusion_check, coincidence, patch_count, row_sum, reciprocity_error, min_entry,
// nonzeros and warnings.
nlohmann::json computeReport(const Scene& scene, const std::string& method, const MethodReport& m, const RunFacts& facts);

// The report's "truncation" object for dropBelow at eps.
nlohmann::json truncationJson(const TruncationResult& t, double eps);

}  // namespace ff
