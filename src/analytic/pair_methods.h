// The analytic methods as MatrixMethods (core/matrix_method.h): the pair methods (exact, contour,
// quadrature; analytic/pair_matrix.h) and adaptive (analytic/adaptive.h).
#pragma once
#include <nlohmann/json.hpp>

#include "analytic/adaptive.h"
#include "analytic/pair_matrix.h"
#include "core/matrix_method.h"

namespace ff {

// exact, contour or quadrature: unoccluded, so on a scene where patches may hide one another the run
// warns that it ignores visibility.
class PairMatrixMethod final : public MatrixMethod {
public:
    explicit PairMatrixMethod(PairOptions options) : options_(std::move(options)) {}

protected:
    std::string name() const override { return pairMethodName(options_.method); }
    MethodMatrix compute(const Scene& scene) override;
    // contour and quadrature compute each row on its own: block by block at no cost. exact computes
    // each pair once for the whole matrix, so block by block (each pair in both its rows' blocks) only
    // where blocks are preferred (streamed output, MPI).
    bool computesBlocks() const override { return options_.method != PairMethod::Exact || blocksPreferred_; }
    void beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) override;
    void computeBlock(const Scene& scene, RowBlock& block) override;
    void endBlocks(const Scene& scene) override;

private:
    void warn(const Scene& scene);
    void finishReport(const Scene& scene);
    PairOptions options_;
    size_t done_ = 0, total_ = 0;
};

// adaptive to a tolerance per entry, with exact shadow clipping; keeps the nonzeros alone with
// options.sparse and states a bound per entry with options.keepBounds.
class AdaptiveMethod final : public MatrixMethod {
public:
    explicit AdaptiveMethod(AdaptiveOptions options) : options_(std::move(options)) {}

protected:
    std::string name() const override { return "adaptive"; }
    MethodMatrix compute(const Scene& scene) override;
    // Rows above 1 + tolerance after the scene's meaning: a warning (the entries meet it, their
    // errors add up with one sign).
    void finish(const Scene& scene, const MethodMatrix& m) override;

private:
    AdaptiveOptions options_;
};

// The report's "adaptive" object: the run's statistics and the bound it stated.
nlohmann::json adaptiveJson(const AdaptiveStats& stats, const AdaptiveOptions& options);

}  // namespace ff
