#include "methods/run_report.h"

namespace ff {

nlohmann::json sceneJson(const Scene& scene) {
    double area = 0.0;
    for (const Patch& p : scene.patches) area += p.area;
    return {{"source", scene.source},
            {"patches", scene.patches.size()},
            {"surfaces", scene.surfaces},
            {"origin", {scene.origin.x, scene.origin.y, scene.origin.z}},
            {"total_area", area}};
}

nlohmann::json coincidenceJson(const Scene& scene) {
    const CoincidenceSummary& c = scene.coincidence;
    return {{"twin_pairs", c.twinPairs},
            {"subsurfaces", c.subsurfaces},
            {"explicit_bases", c.explicitBases},
            {"duplicates", c.duplicates},
            {"partial_overlaps", c.partialOverlaps},
            {"meaning",
             "twins (coplanar, facing opposite ways, overlapping) are one opaque sheet, each face exchanging with its "
             "own side; a subsurface (coplanar, same facing, inside its base) replaces its base where they overlap: "
             "the base's row and column are its net part's, and its area the net area"}};
}

nlohmann::json computeReport(const Scene& scene, const std::string& method, const MethodReport& m, const RunFacts& facts) {
    nlohmann::json report = m.fragment;
    report["formfactor_version"] = FF_VERSION;
    report["command"] = "compute";
    report["scene"] = sceneJson(scene);
    report["method"] = method;
    report["parameters"] = m.parameters;
    report["visibility"] = m.visibility;
    report["occlusion_check"] = {{"checked", facts.occlusionChecked}, {"may_occlude", facts.mayOcclude}};
    report["coincidence"] = coincidenceJson(scene);
    report["patch_count"] = scene.patches.size();
    report["row_sum"] = {{"min", facts.stats.minRowSum}, {"max", facts.stats.maxRowSum}};
    report["reciprocity_error"] =
        facts.reciprocityChecked ? nlohmann::json(facts.stats.reciprocityError) : nlohmann::json(nullptr);
    report["min_entry"] = facts.stats.minEntry;
    report["nonzeros"] = facts.stats.nonzeros;
    report["warnings"] = facts.warnings;
    return report;
}

nlohmann::json truncationJson(const TruncationResult& t, double eps) {
    return {{"eps", eps},
            {"kept_entries", t.keptEntries},
            {"dropped_entries", t.droppedEntries},
            {"max_dropped_per_row", t.maxDroppedRow},
            {"dropped_per_row", t.droppedPerRow},
            {"max_row_change_after_rescaling", t.maxRowError},
            {"emptied_rows", t.emptiedRows},
            {"scale_range", {t.minScale, t.maxScale}},
            {"sweeps", t.sweeps},
            {"rounds", t.rounds},
            {"algorithm", "pairs with an entry below eps dropped both ways; the rest scaled "
                          "symmetrically (Sinkhorn) to the rows' sums before the drop"}};
}

}  // namespace ff
