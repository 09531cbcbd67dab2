// View3D 3.2's handling of a .vs3 model around the integration. Sources: NREL/View3D-3.2 src/view3d.c
// (the mask/null pre-pass), v3main.c (the order of the post-processing steps, row mode), viewpp.c
// (DelNull, Separate, Combine, NormAF, IntFac). View3D works in place on the lower triangle of a
// symmetric AF in float-rounded areas; we apply the same steps as explicit matrix products on the full
// AF in double (header: the equivalences), and differ where View3D 3.2 slips (emissivities after
// combination, row mode with masks), as stated in the header.
#include "view3d/view3d.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "analytic/pair_methods.h"
#include "core/enclosure.h"
#include "core/error.h"

namespace ff {

namespace {

// View3D's limits (getdat.c GetSrfD, v3main.c NormAF calls). Its NormAF limit is the float 1.0e-7f.
constexpr double kMaxEmissivity = 0.999, kMinEmissivity = 0.001;
constexpr double kEmissivityClampAbove = 0.99901, kEmissivityClampBelow = 0.00099;
constexpr double kNormalizeLimit = static_cast<double>(1.0e-7f);
constexpr int kNormalizeSweeps = 100, kEmitNormalizeSweeps = 30;

size_t radiatingCount(const Vs3Model& model) {
    size_t r = 0;
    while (r < model.surfaces.size() && model.surfaces[r].type != Vs3Type::Obstruction) ++r;
    for (size_t k = r; k < model.surfaces.size(); ++k)
        FF_CHECK(int(model.surfaces[k].type), ==, int(Vs3Type::Obstruction));
    return r;
}

bool isMaskOrNull(Vs3Type t) {
    return t == Vs3Type::Mask || t == Vs3Type::Null;
}

// Step 1 on the radiating surfaces: AF after the masks and nulls block their bases.
Matrix maskedInterchange(const Vs3Model& model, const Matrix& raw, size_t r) {
    FF_CHECK(raw.n, ==, model.surfaces.size());
    Matrix af(r);
    for (size_t i = 0; i < r; ++i)
        for (size_t j = 0; j < r; ++j) af(i, j) = model.scene.patches[i].area * raw(i, j);
    bool any = false;
    for (size_t s = 0; s < r; ++s) any = any || isMaskOrNull(model.surfaces[s].type);
    if (!any) return af;
    Matrix rows = af;
    for (size_t s = 0; s < r; ++s) {
        if (!isMaskOrNull(model.surfaces[s].type)) continue;
        const size_t b = size_t(model.surfaces[s].base - 1);
        for (size_t j = 0; j < r; ++j) rows(b, j) -= af(s, j);
    }
    Matrix both = rows;
    for (size_t s = 0; s < r; ++s) {
        if (!isMaskOrNull(model.surfaces[s].type)) continue;
        const size_t b = size_t(model.surfaces[s].base - 1);
        for (size_t j = 0; j < r; ++j) both(j, b) -= rows(j, s);
    }
    for (size_t s = 0; s < r; ++s) {
        if (!isMaskOrNull(model.surfaces[s].type)) continue;
        const size_t b = size_t(model.surfaces[s].base - 1);
        for (size_t j = 0; j < r; ++j) both(s, j) = both(j, s) = 0.0;
        both(s, b) = both(b, s) = model.scene.patches[s].area;
    }
    return both;
}

std::string number(double v) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);
    return std::string(buf, res.ptr);
}

}  // namespace

Scene view3dComputeScene(const Vs3Model& model) {
    SceneBuilder builder(model.scene.source);
    for (const Vec3& v : model.vertices) builder.addVertex(v);
    for (size_t k = 0; k < model.surfaces.size(); ++k) {
        const Vs3Surface& s = model.surfaces[k];
        const Patch& p = model.scene.patches[k];
        std::vector<int> ids = p.vertexIds;
        if (isMaskOrNull(s.type)) std::reverse(ids.begin(), ids.end());
        builder.addPatch(ids, builder.surface(model.scene.surfaces[size_t(p.surface)]), p.line, p.obstruction);
    }
    return builder.build();
}

bool modelSceneIsComputeScene(const Vs3Model& model) {
    for (const Vs3Surface& s : model.surfaces)
        if (isMaskOrNull(s.type) || s.base != 0) return false;
    return true;
}

Matrix computeView3DMatrix(const Vs3Model& model, double tolerance, int threads, bool adaptive) {
    // The pipeline below gives the model's masks, nulls and subsurfaces their meaning in View3D's
    // order, so the integrator's matrix is taken as computed (computeRaw, computeAdaptiveMatrix),
    // before any scene meaning.
    if (adaptive) return computeView3DMatrix(model, tolerance, threads, ObstructedTest::Sum).f;
    PairOptions options;
    options.method = PairMethod::Exact;
    options.threads = threads;
    return withComputeScene(model, [&](const Scene& scene) { return PairMatrixMethod(options).computeRaw(scene).f; });
}

View3DMatrix computeView3DMatrix(const Vs3Model& model, double tolerance, int threads, ObstructedTest test) {
    AdaptiveOptions options;
    options.tolerance = std::clamp(tolerance, 1e-13, 0.1);
    options.threads = threads;
    options.obstructedTest = test;
    AdaptiveResult r =
        withComputeScene(model, [&](const Scene& scene) { return computeAdaptiveMatrix(scene, options); });
    return {std::move(r.f), r.stats};
}

View3DResult view3dPostProcess(const Vs3Model& model, Matrix raw) {
    View3DResult result;
    const size_t r = radiatingCount(model);
    const std::vector<Vs3Surface>& surf = model.surfaces;

    // Emissivities as View3D reads them.
    std::vector<double> emit(r);
    for (size_t k = 0; k < r; ++k) {
        emit[k] = surf[k].emit;
        if (emit[k] > kEmissivityClampAbove || emit[k] < kEmissivityClampBelow) {
            const double clamped = emit[k] > kEmissivityClampAbove ? kMaxEmissivity : kMinEmissivity;
            result.warnings.push_back(model.scene.source + ":" + std::to_string(surf[k].line) + ": emissivity " +
                                      number(emit[k]) + " of surface " + std::to_string(k + 1) + " replaced by " +
                                      number(clamped) + ", as View3D does");
            emit[k] = clamped;
        }
    }

    // A model of plain surfaces only (no masks, nulls, subsurfaces, combinations, O surfaces) skips
    // steps 1 to 4, which are identities then, and works in place: no N×N copy.
    bool plain = r == surf.size();
    for (size_t k = 0; k < r && plain; ++k)
        plain = surf[k].type == Vs3Type::Surface && surf[k].base == 0 && surf[k].cmb == 0;
    size_t m = 0;
    Matrix g;
    std::vector<double> ag, eg;
    if (plain) {
        FF_CHECK(raw.n, ==, r);
        m = r;
        ag.resize(m);
        for (size_t i = 0; i < m; ++i) {
            ag[i] = model.scene.patches[i].area;
            for (size_t j = 0; j < m; ++j) raw(i, j) *= ag[i];
            result.names.push_back(surf[i].name);
        }
        g = std::move(raw);
        eg = emit;
        result.outputOf.resize(m);
        for (size_t i = 0; i < m; ++i) result.outputOf[i] = static_cast<int>(i);
    } else {
        // 1. masks and nulls
        Matrix af = maskedInterchange(model, raw, r);
        std::vector<double> area(r);
        for (size_t k = 0; k < r; ++k) area[k] = model.scene.patches[k].area;

        // 2. nulls leave; their area leaves their base
        std::vector<size_t> alive;
        for (size_t k = 0; k < r; ++k) {
            if (surf[k].type == Vs3Type::Null)
                area[size_t(surf[k].base - 1)] -= area[k];
            else
                alive.push_back(k);
        }
        std::vector<int> index(r, -1);  // model surface -> row of the reduced matrix
        for (size_t i = 0; i < alive.size(); ++i) index[alive[i]] = static_cast<int>(i);
        const size_t n = alive.size();
        Matrix a(n);
        std::vector<double> ar(n);
        for (size_t i = 0; i < n; ++i) {
            ar[i] = area[alive[i]];
            for (size_t j = 0; j < n; ++j) a(i, j) = af(alive[i], alive[j]);
        }

        // 3. separation: b' = b − Σ subsurfaces, P·AF·Pᵀ, from the unseparated values
        {
            std::vector<std::pair<size_t, size_t>> subOf;  // (sub, base) rows of the reduced matrix
            for (size_t i = 0; i < n; ++i) {
                const Vs3Surface& s = surf[alive[i]];
                if (s.type != Vs3Type::Surface || s.base == 0 || size_t(s.base) > r) continue;  // base O: no separation
                subOf.emplace_back(i, size_t(index[size_t(s.base - 1)]));
            }
            if (!subOf.empty()) {
                Matrix rows = a;
                std::vector<double> net = ar;
                for (const auto& [k, b] : subOf) {
                    for (size_t j = 0; j < n; ++j) rows(b, j) -= a(k, j);
                    net[b] -= ar[k];
                }
                Matrix both = rows;
                for (const auto& [k, b] : subOf)
                    for (size_t j = 0; j < n; ++j) both(j, b) -= rows(j, k);
                a = std::move(both);
                ar = std::move(net);
            }
        }

        // 4. combination into the first piece: Q·AF·Qᵀ
        std::vector<int> group(n);
        std::vector<size_t> outputs;  // reduced row of each output surface
        for (size_t i = 0; i < n; ++i) {
            if (surf[alive[i]].cmb == 0) {
                group[i] = static_cast<int>(outputs.size());
                outputs.push_back(i);
            }
        }
        for (size_t i = 0; i < n; ++i) {
            const int c = surf[alive[i]].cmb;
            if (c != 0) group[i] = group[size_t(index[size_t(c - 1)])];
        }
        m = outputs.size();
        g = Matrix(m);
        ag.assign(m, 0.0);
        for (size_t i = 0; i < n; ++i) {
            ag[size_t(group[i])] += ar[i];
            for (size_t j = 0; j < n; ++j) g(size_t(group[i]), size_t(group[j])) += a(i, j);
        }
        eg.resize(m);
        for (size_t o = 0; o < m; ++o) {
            const size_t target = alive[outputs[o]];
            eg[o] = emit[target];
            result.names.push_back(surf[target].name);
        }
        for (size_t i = 0; i < n; ++i) {
            const size_t k = alive[i];
            const double e = eg[size_t(group[i])];
            if (surf[k].cmb != 0 && emit[k] != e)
                result.warnings.push_back(model.scene.source + ":" + std::to_string(surf[k].line) + ": surface " +
                                          std::to_string(k + 1) + " has emissivity " + number(emit[k]) +
                                          " but is combined into surface " + std::to_string(surf[k].cmb) + ", whose " +
                                          number(e) + " the combination keeps");
        }
        result.outputOf.assign(surf.size(), -1);
        for (size_t i = 0; i < n; ++i) result.outputOf[alive[i]] = group[i];
    }

    // 5. exact symmetry: each pair once, in tiles (a column walk over a 3456² matrix misses the cache at
    // every step).
    double largest = 0.0, asym = 0.0;
    constexpr size_t kTile = 64;
    for (size_t ib = 0; ib < m; ib += kTile)
        for (size_t jb = 0; jb <= ib; jb += kTile)
            for (size_t i = ib; i < std::min(ib + kTile, m); ++i)
                for (size_t j = jb; j < std::min(jb + kTile, i + 1); ++j) {
                    const double a = g(i, j), b = g(j, i);
                    largest = std::max({largest, std::abs(a), std::abs(b)});
                    asym = std::max(asym, std::abs(a - b));
                    g(i, j) = g(j, i) = i == j ? a : 0.5 * (a + b);
                }
    result.asymmetry = largest > 0.0 ? asym / largest : 0.0;

    // 6., 7. enclosure and emissivities
    const Vs3Controls& c = model.controls;
    if (c.encl) {
        result.normalization = normalizeEnclosure(g, ag, std::vector<double>(m, 1.0), kNormalizeLimit, kNormalizeSweeps,
                                                  model.scene.source);
        if (!result.normalization.converged)
            result.warnings.push_back("normalisation did not converge in " + std::to_string(kNormalizeSweeps) +
                                      " sweeps (max row error " + number(result.normalization.maxRowError) +
                                      "), as View3D reports 'Too many iterations for normalization'");
    }
    if (c.emit) {
        g = totalInterchangeAreas(g, ag, eg);
        if (c.encl) {
            result.emitNormalization =
                normalizeEnclosure(g, ag, eg, kNormalizeLimit, kEmitNormalizeSweeps, model.scene.source);
            if (!result.emitNormalization.converged)
                result.warnings.push_back("normalisation after the emissivities did not converge in " +
                                          std::to_string(kEmitNormalizeSweeps) + " sweeps");
        }
    }

    // 8. F = AF / A
    View3DFile& f = result.file;
    f.format = c.out;
    f.encl = c.encl ? 1 : 0;
    f.emit = c.emit ? 1 : 0;
    f.area = ag;
    f.emissivity = eg;
    for (size_t i = 0; i < m; ++i)
        for (size_t j = 0; j < m; ++j) g(i, j) /= ag[i];
    f.f = std::move(g);
    return result;
}

std::string view3dRowReport(const Vs3Model& model, const Matrix& raw) {
    const size_t r = radiatingCount(model);
    const int row = model.controls.row, col = model.controls.col;
    FF_CHECK(row, >=, 1);
    FF_CHECK(size_t(row), <=, r);
    const Matrix af = maskedInterchange(model, raw, r);
    const size_t i = size_t(row - 1);
    const double inverseArea = 1.0 / model.scene.patches[i].area;
    std::string out;
    auto line = [&](size_t j) {
        const double v = af(i, j) * inverseArea;
        for (const std::string& part : {std::string("F["), std::to_string(row), std::string("]["),
                                        std::to_string(j + 1), std::string("] = "), number(v), std::string("\n")})
            out += part;
        return v;
    };
    if (col > 0) {
        line(size_t(col - 1));
        return out;
    }
    double sum = 0.0;
    for (size_t j = 0; j < r; ++j) sum += line(j);
    out += "    sum = ";
    out += number(sum);
    out += "\n";
    return out;
}

}  // namespace ff
