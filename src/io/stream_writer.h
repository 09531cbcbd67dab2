// Streaming sparse output (a RowSink, core/row_sink.h): rows are written to disk as they arrive, in
// blocks of rows, so a run's memory is its rows in flight, never N²; and a killed run resumes after its
// last complete block and ends with the same bytes as an uninterrupted one.
//
// While a run goes, PATH.partial/ holds what is written so far: the rows' nonzeros (body.mtx, the
// Matrix Market lines; or indices.bin, data.bin, error.bin and indptr.bin for HDF5), and journal.json,
// rewritten (write, fsync, rename) after every complete block: the run's identity (method, options,
// scene and its hash, rows per block, format), the rows done and each file's size at that point. A
// resumed run checks the identity, cuts every file back to the journal's sizes and goes on from its
// row. At the end the file is assembled at PATH (.mtx: header, size line, the lines; .h5: by
// `finishH5`, h5/h5_matrix.h) and PATH.partial/ is removed. PATH.partial.lock is held (flock) while a
// run writes, so a second run on the same output is refused instead of mixing its rows in.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/row_sink.h"

namespace ff {

enum class StreamFormat { MatrixMarket, Hdf5 };

// What a finished stream holds, for the HDF5 assembly and the report.
struct StreamParts {
    std::string directory;        // PATH.partial
    std::string path;             // PATH
    size_t n = 0;                 // rows and columns
    uint64_t nonzeros = 0;
    bool withErrors = false;
    std::vector<double> areas;    // one per row (the separated areas)
    nlohmann::json identity;      // the run's identity (attributes of the file)
    // Over the rows written: their sums' range and the smallest entry (0 where a row has absent zeros).
    double minRowSum = std::numeric_limits<double>::infinity();
    double maxRowSum = -std::numeric_limits<double>::infinity();
    double minEntry = std::numeric_limits<double>::infinity();
};

class StreamWriter final : public RowSink {
public:
    // identity: what must match for a resume (any JSON; compared as a whole). rowsPerBlock: the
    // method's blocks (a journal entry per block). With resume and a PATH.partial/ of the same
    // identity, resumeRow() is its rows done; a PATH.partial/ of another identity is refused
    // (InputError naming PATH.partial and the first differing key); without resume any old one is
    // replaced. finishHdf5 assembles PATH from the parts (StreamFormat::Hdf5 only).
    StreamWriter(std::string path, StreamFormat format, nlohmann::json identity, size_t rowsPerBlock, bool resume,
                 std::vector<double> areas, std::function<void(const StreamParts&)> finishHdf5 = {});
    ~StreamWriter() override;
    StreamWriter(const StreamWriter&) = delete;
    StreamWriter& operator=(const StreamWriter&) = delete;

    size_t resumeRow() const { return resumeRow_; }
    bool resumed() const { return resumeRow_ > 0; }

    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override;
    void end() override;

    const StreamParts& parts() const { return parts_; }

private:
    struct File {
        std::string name;
        int fd = -1;
        uint64_t size = 0;
    };
    void openFiles(bool keep);
    void append(File& f, const void* data, size_t bytes);
    void commitBlock();
    void writeJournal();
    void closeFiles();

    StreamFormat format_;
    size_t rowsPerBlock_;
    std::function<void(const StreamParts&)> finishHdf5_;
    StreamParts parts_;
    size_t resumeRow_ = 0;
    size_t nextRow_ = 0;
    std::vector<File> files_;  // body (mtx) or indices, data, indptr, error (h5)
    nlohmann::json journalSizes_;  // a resumed run's file sizes at its last complete block
    std::string buffer_;       // a block's mtx lines
    std::vector<uint32_t> indices_;
    std::vector<double> data_, errors_;
    std::vector<uint64_t> indptr_;
    bool ended_ = false;
    std::string lockPath_;  // PATH.partial.lock, flocked while the run goes
    int lockFd_ = -1;
};

// The path of a stream's partial directory.
std::string streamPartialDirectory(const std::string& path);

}  // namespace ff
