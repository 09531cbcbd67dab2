// The one interface every method implements (DESIGN.md: MatrixMethod). A method is built from its
// options (methods/method_factory.h builds any of them by name), computes F over a scene and pushes
// the rows asked for into a RowSink (core/row_sink.h), with the scene's meaning applied in one place
// (core/coincidence.h: subsurface separation, obstruction-only patches), and says what it did in a
// MethodReport. The CLI, the study and auto drive every method through it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/coincidence.h"
#include "core/matrix.h"
#include "core/row_sink.h"
#include "core/scene.h"

namespace ff {

// Rows [first, last) of F, clipped to the scene's patches.
struct RowRange {
    size_t first = 0;
    size_t last = std::numeric_limits<size_t>::max();
};

// What a method says about a run, for the report and the console (filled by MatrixMethod::run).
struct MethodReport {
    std::string method;                 // its name: exact, contour, ..., auto
    nlohmann::json parameters = nlohmann::json::object();  // the report's "parameters"
    // Keys added to the report beside the common ones: "adaptive", "raster", "rays", "auto",
    // "receiver_count", ...
    nlohmann::json fragment = nlohmann::json::object();
    std::string visibility = "none";    // none, item-buffer, ray-cast, shadow-clipped, by auto's choice
    std::vector<std::string> warnings;  // what the run found, in the order found
    std::string detail;                 // the console's method line after the name
    // What the rows' errors are: "standard errors" (sampling), "stated errors" (bounds or estimates),
    // "" when the method states none.
    std::string errorKind;
};

// Rows [first, first + rows) of F, one entry per patch each (row-major), with their stated errors
// (empty when the method states none).
struct RowBlock {
    size_t first = 0, rows = 0, n = 0;
    std::vector<double> values;
    std::vector<double> errors;
};

// The matrix a method computes, before the scene's meaning is applied.
struct MethodMatrix {
    Matrix f;                            // dense; 0×0 when sparse holds the result
    std::optional<SparseMatrix> sparse;  // the nonzeros, for methods that can keep only them
    Matrix errors;                       // stated error per entry, 0×0 when none
};

class MatrixMethod {
public:
    virtual ~MatrixMethod() = default;
    MatrixMethod() = default;
    MatrixMethod(const MatrixMethod&) = delete;
    MatrixMethod& operator=(const MatrixMethod&) = delete;

    // Computes F over `scene` and pushes rows [rows.first, rows.last) into `sink`, in increasing
    // order (begin, put per row, end), each with its stated errors where the method has them. The
    // matrix means what core/coincidence.h says (applySceneMeaning with this method's BaseColumns,
    // error bounds through the same combination). Throws InputError for options the scene cannot
    // meet (no GL context, a receiver rule it cannot use).
    void run(const Scene& scene, RowSink& sink, RowRange rows = {});
    // A run whose row blocks are handed out one at a time (MPI): begun once with the run's rows, then
    // any of its blocks (aligned to rowBlock) in any order, each pushed to a sink of its own (begin,
    // put, end), then ended once; the report covers every block computed. Only where streams(scene).
    void beginBlockRun(const Scene& scene, RowRange rows);
    void runBlock(const Scene& scene, RowSink& sink, size_t first, size_t last);
    void endBlockRun(const Scene& scene);
    // Builds what runs on `scene` need before their first row (a GL context with the scene uploaded,
    // an Embree BVH), so that a driver that times runs can leave it out; run() calls it when this
    // scene (the same object with the same geometry) was not prepared.
    void prepare(const Scene& scene);
    // Drops what prepare built (a GL context must go in the thread that made it current).
    void release() {
        releasePrepared();
        prepared_ = nullptr;
    }
    // The whole matrix before the scene's meaning, for a method made of others (auto): the parts are
    // computed raw and the composite's own run applies the meaning once. report() says what it did.
    MethodMatrix computeRaw(const Scene& scene);
    // After run or computeRaw: what it did.
    const MethodReport& report() const { return report_; }
    // Whether a method that could compute its whole matrix faster should compute block by block
    // anyway (exact: twice the kernel work, memory for one block): for streamed output and MPI.
    void preferBlocks(bool on) { blocksPreferred_ = on; }
    // Rows per block for the methods that compute block by block (0: defaultRowBlock of the scene).
    void setRowBlock(size_t rows) { rowBlock_ = rows; }
    size_t rowBlock(size_t patches) const { return rowBlock_ > 0 ? rowBlock_ : defaultRowBlock(patches); }
    // About 4 Mi entries (32 MiB) per block, 1 to 1024 rows, a multiple of 64 from 64 rows.
    static size_t defaultRowBlock(size_t patches);
    // Whether a run on this scene computes block by block: memory for one block of rows, not N².
    bool streams(const Scene& scene) const { return computesBlocks() && scene.coincidence.subsurfaces == 0; }

protected:
    // The whole matrix, in the method's own meaning of base columns; fills report_ (not its method
    // name or the warnings that finish adds).
    virtual MethodMatrix compute(const Scene& scene) = 0;
    virtual std::string name() const = 0;
    // The point methods' rows are independent given the scene: they may compute rows block by block
    // (beginBlocks, computeBlock per block, endBlocks), which run does where the scene's meaning is
    // row-local (no subsurfaces: only obstruction-only zeros). A block's rows must be bit for bit
    // those of compute.
    virtual bool computesBlocks() const { return false; }
    virtual bool blockErrors() const { return false; }  // whether computeBlock fills errors
    // Before the first block of a run (rows [first, last), blocks of `rowsPerBlock` aligned to it).
    virtual void beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) {
        static_cast<void>(scene), static_cast<void>(first), static_cast<void>(last), static_cast<void>(rowsPerBlock);
    }
    // block.first, rows and n are set, values (and errors, with blockErrors) zeroed.
    virtual void computeBlock(const Scene& scene, RowBlock& block) {
        static_cast<void>(scene), static_cast<void>(block);
    }
    // After the last block: the report.
    virtual void endBlocks(const Scene& scene) { static_cast<void>(scene); }
    // What prepare() builds, and drops; the default needs nothing.
    virtual void prepareFor(const Scene& scene) { static_cast<void>(scene); }
    virtual void releasePrepared() {}
    // How the matrix counts a base's column before separation (core/coincidence.h).
    virtual BaseColumns baseColumns() const { return BaseColumns::Whole; }
    // After the scene's meaning is applied, before the rows are pushed (checks on the final rows).
    virtual void finish(const Scene& scene, const MethodMatrix& m) {
        static_cast<void>(scene);
        static_cast<void>(m);
    }
    // The thread count a run with `threads` uses (0: all hardware threads), for its report.
    static int threadsUsed(int threads);
    MethodReport report_;
    bool blocksPreferred_ = false;  // preferBlocks

private:
    void runBlocks(const Scene& scene, RowSink& sink, size_t first, size_t last);
    void pushBlock(const Scene& scene, RowSink& sink, size_t first, size_t last, RowBlock& block);
    std::vector<size_t> obstructions_;  // of the block run
    size_t rowBlock_ = 0;
    const Scene* prepared_ = nullptr;
    uint64_t preparedHash_ = 0;
};

// {"max": ..., "mean": ...} of a matrix of stated errors.
nlohmann::json errorSummaryJson(const Matrix& errors);

}  // namespace ff
