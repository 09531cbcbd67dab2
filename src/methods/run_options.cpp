#include "methods/run_options.h"

#include <utility>

namespace ff {

void checkMethodOptions(const MethodSpec& spec, bool toleranceGiven) {
    const bool adaptive = spec.method == "adaptive";
    if (toleranceGiven && spec.method != "auto" && !adaptive)
        throw InputError::ofParameter("tolerance", "applies to --method auto and adaptive only (--method " + spec.method +
                                                       " has its own resolution options)");
    if (toleranceGiven && !(spec.tolerance > 0.0))
        throw InputError::ofParameter("tolerance", "expected a positive number, the max error asked of each entry");
    if (spec.sparse && !adaptive)
        throw InputError::ofParameter("sparse", "applies to --method adaptive only (the other methods fill the dense matrix)");
    if (spec.elementTest && !adaptive)
        throw InputError::ofParameter("obstructed test", "element applies to --method adaptive only (the only method "
                                                         "that refines obstructed pairs by elements)");
}

void checkRows(RowRange rows, size_t n, const std::string& text) {
    if (rows.first >= rows.last || rows.last > n)
        throw InputError::ofParameter("rows", "rows " + text + " are not a nonempty part of the scene's 0:" + std::to_string(n));
}

void checkDropBelow(double eps, bool bySurface, bool errorOutput, bool resume, bool someRows) {
    if (!(eps > 0.0)) return;
    if (bySurface || errorOutput || resume)
        throw InputError::ofParameter("drop below", "works on the patch matrix alone: leave out --by-surface, "
                                                    "--error-output and --resume");
    if (someRows)
        throw InputError::ofParameter("drop below",
                                      "needs every row (its redistribution keeps A_i F_ij = A_j F_ji): leave out --rows");
}

std::string withFlag(const InputError& e) {
    static const std::pair<const char*, const char*> kFlags[] = {
        {"tolerance", "--tolerance"},         {"resolution", "--resolution"},
        {"plane half-width", "--plane-extent"}, {"GL backend", "--backend"},
        {"receiver rule", "--receivers"},     {"dump directory", "--dump-item-buffers"},
        {"suite", "--suite"},                 {"output directory", "--output"},
        {"method", "--method"},               {"order", "--order"},
        {"delta rule", "--delta"},            {"rays", "--rays"},
        {"seed", "--seed"},                   {"sampling", "--sampling"},
        {"visibility samples", "--visibility-samples"}, {"threads", "--threads"},
        {"sparse", "--sparse"},               {"rows", "--rows"},
        {"obstructed test", "--obstructed-test"},
        {"drop below", "--drop-below"},       {"receiving point", "--at"},
        {"normal", "--normal"},               {"ambient temperature", "--ambient"},
        {"patch size", "--patch-size"},       {"camera", "--camera"},
        {"field of view", "--fov"},           {"image size", "--width/--height"},
        {"lights", "--lights"}};
    if (e.parameter().empty()) return e.what();
    for (const auto& [meaning, flag] : kFlags)
        if (e.parameter() == meaning) return std::string(flag) + ": " + e.message();
    return e.what();
}

}  // namespace ff
