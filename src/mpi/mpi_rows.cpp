#include "mpi/mpi_rows.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <vector>

#include "core/error.h"

namespace ff {

namespace {

bool gActive = false;
int gRank = 0, gSize = 1;

enum Tag : int { kRequest = 1, kAssign = 2, kResult = 3, kStop = 4, kReport = 5 };

// One block's rows as their stored entries (a value or an error whose bits are not +0), which give
// back the dense rows bit for bit.
struct BlockRows {
    size_t first = 0, rows = 0;
    bool withErrors = false;
    std::vector<uint64_t> rowStart{0};
    std::vector<uint32_t> columns;
    std::vector<double> values, errors;
};

class BlockCollector final : public RowSink {
public:
    explicit BlockCollector(BlockRows& out) : out_(out) {}
    void begin(const Scene&, bool withErrors) override { out_.withErrors = withErrors; }
    void put(const RowView& r) override {
        if (out_.rows == 0) out_.first = r.row;
        for (size_t k = 0; k < r.values.size(); ++k) {
            const size_t j = r.dense() ? k : size_t(r.columns[k]);
            const double v = r.values[k], e = r.errors.empty() ? 0.0 : r.errors[k];
            if (std::bit_cast<uint64_t>(v) == 0 && std::bit_cast<uint64_t>(e) == 0) continue;
            out_.columns.push_back(uint32_t(j));
            out_.values.push_back(v);
            if (out_.withErrors) out_.errors.push_back(e);
        }
        out_.rowStart.push_back(out_.columns.size());
        ++out_.rows;
    }

private:
    BlockRows& out_;
};

void sendBlock(const BlockRows& b, int to) {
    const uint64_t head[4] = {b.first, b.rows, b.withErrors ? 1u : 0u, b.columns.size()};
    MPI_Send(head, 4, MPI_UINT64_T, to, kResult, MPI_COMM_WORLD);
    MPI_Send(b.rowStart.data(), int(b.rowStart.size()), MPI_UINT64_T, to, kResult, MPI_COMM_WORLD);
    MPI_Send(b.columns.data(), int(b.columns.size()), MPI_UINT32_T, to, kResult, MPI_COMM_WORLD);
    MPI_Send(b.values.data(), int(b.values.size()), MPI_DOUBLE, to, kResult, MPI_COMM_WORLD);
    if (b.withErrors) MPI_Send(b.errors.data(), int(b.errors.size()), MPI_DOUBLE, to, kResult, MPI_COMM_WORLD);
}

BlockRows receiveBlock(int from) {
    uint64_t head[4];
    MPI_Recv(head, 4, MPI_UINT64_T, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    BlockRows b;
    b.first = head[0];
    b.rows = head[1];
    b.withErrors = head[2] != 0;
    b.rowStart.resize(b.rows + 1);
    b.columns.resize(head[3]);
    b.values.resize(head[3]);
    MPI_Recv(b.rowStart.data(), int(b.rowStart.size()), MPI_UINT64_T, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    MPI_Recv(b.columns.data(), int(b.columns.size()), MPI_UINT32_T, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    MPI_Recv(b.values.data(), int(b.values.size()), MPI_DOUBLE, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (b.withErrors) {
        b.errors.resize(head[3]);
        MPI_Recv(b.errors.data(), int(b.errors.size()), MPI_DOUBLE, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return b;
}

// The block's rows, dense again, into the sink.
void emit(const BlockRows& b, size_t n, RowSink& sink) {
    std::vector<double> row(n), err(b.withErrors ? n : 0);
    for (size_t r = 0; r < b.rows; ++r) {
        std::fill(row.begin(), row.end(), 0.0);
        std::fill(err.begin(), err.end(), 0.0);
        for (uint64_t k = b.rowStart[r]; k < b.rowStart[r + 1]; ++k) {
            row[b.columns[k]] = b.values[k];
            if (b.withErrors) err[b.columns[k]] = b.errors[k];
        }
        RowView v;
        v.row = b.first + r;
        v.values = row;
        if (b.withErrors) v.errors = err;
        sink.put(v);
    }
}

// One block of a run begun with beginBlockRun.
BlockRows computeBlock(MatrixMethod& method, const Scene& scene, size_t first, size_t last) {
    BlockRows b;
    BlockCollector collector(b);
    method.runBlock(scene, collector, first, last);
    b.first = first;
    return b;
}

// What a rank's method said about the blocks it computed, for rank 0's report.
nlohmann::json rankReport(const MatrixMethod& method, size_t blocks) {
    const MethodReport& r = method.report();
    return {{"rank", gRank}, {"blocks", blocks}, {"fragment", r.fragment}, {"warnings", r.warnings}};
}

void sendReport(const nlohmann::json& report) {
    const std::string text = report.dump();
    MPI_Send(text.data(), int(text.size()), MPI_CHAR, 0, kReport, MPI_COMM_WORLD);
}

nlohmann::json receiveReport(int from) {
    MPI_Status status;
    MPI_Probe(from, kReport, MPI_COMM_WORLD, &status);
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string text(size_t(count), '\0');
    MPI_Recv(text.data(), count, MPI_CHAR, from, kReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return nlohmann::json::parse(text);
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
    const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (!size) size = std::getenv("PMI_SIZE");
    if (!size || std::atoi(size) <= 1) return;
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &gRank);
    MPI_Comm_size(MPI_COMM_WORLD, &gSize);
    gActive = true;
}

MpiSession::~MpiSession() {
    if (gActive) MPI_Finalize();
}

void MpiSession::abort(int code) {
    if (gActive) MPI_Abort(MPI_COMM_WORLD, code);
}

uint64_t MpiSession::fromRank0(uint64_t value) {
    if (gActive) MPI_Bcast(&value, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    return value;
}

int MpiSession::rank() { return gRank; }
int MpiSession::size() { return gSize; }

DistributedStats runDistributed(MatrixMethod& method, const Scene& scene, RowSink& sink, RowRange rows,
                                const std::function<void(size_t, size_t)>& progress) {
    DistributedStats stats;
    const size_t n = scene.patches.size();
    const size_t first = std::min(rows.first, n), last = std::min(rows.last, n);
    if (!gActive || gSize == 1) {
        method.run(scene, sink, rows);
        return stats;
    }
    // Methods that compute the whole matrix first: rank 0 alone.
    if (!method.streams(scene)) {
        if (gRank == 0) method.run(scene, sink, rows);
        MPI_Barrier(MPI_COMM_WORLD);
        return stats;
    }
    const size_t per = method.rowBlock(n);
    std::vector<std::pair<size_t, size_t>> blocks;
    for (size_t b = first; b < last;) {
        const size_t e = std::min(last, (b / per + 1) * per);
        blocks.push_back({b, e});
        b = e;
    }
    stats.blocks = blocks.size();
    if (gRank != 0) {
        method.beginBlockRun(scene, RowRange{first, last});
        size_t mine = 0;
        for (;;) {
            const int ask = 1;
            MPI_Send(&ask, 1, MPI_INT, 0, kRequest, MPI_COMM_WORLD);
            int64_t k = -1;
            MPI_Recv(&k, 1, MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (k < 0) break;
            sendBlock(computeBlock(method, scene, blocks[size_t(k)].first, blocks[size_t(k)].second), 0);
            ++mine;
        }
        method.endBlockRun(scene);
        sendReport(rankReport(method, mine));
        return stats;
    }
    // Rank 0: a thread computes blocks (it owns the method, and its GL context, for the run) while
    // this thread answers the other ranks and writes the finished blocks in row order.
    stats.blocksPerRank.assign(size_t(gSize), 0);
    std::mutex mutex;
    std::map<size_t, BlockRows> done;  // finished blocks waiting for their turn
    size_t next = 0;
    std::exception_ptr failure;
    std::thread computer([&] {
        try {
            method.beginBlockRun(scene, RowRange{first, last});
            for (;;) {
                size_t k;
                {
                    const std::lock_guard<std::mutex> lock(mutex);
                    if (next >= blocks.size()) break;
                    k = next++;
                    ++stats.blocksPerRank[0];
                }
                BlockRows b = computeBlock(method, scene, blocks[k].first, blocks[k].second);
                const std::lock_guard<std::mutex> lock(mutex);
                done.emplace(k, std::move(b));
            }
            method.endBlockRun(scene);
            method.release();  // its GL context, in the thread that made it current
        } catch (...) {
            const std::lock_guard<std::mutex> lock(mutex);
            failure = std::current_exception();
        }
    });
    size_t emitted = 0, rowsDone = 0;
    int stopped = 0;
    bool begun = false;
    while (emitted < blocks.size() || stopped < gSize - 1) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
        if (flag && status.MPI_TAG == kRequest) {
            int ask = 0;
            MPI_Recv(&ask, 1, MPI_INT, status.MPI_SOURCE, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            int64_t k = -1;
            {
                const std::lock_guard<std::mutex> lock(mutex);
                if (next < blocks.size()) {
                    k = int64_t(next++);
                    ++stats.blocksPerRank[size_t(status.MPI_SOURCE)];
                }
            }
            if (k < 0) ++stopped;
            MPI_Send(&k, 1, MPI_INT64_T, status.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
        } else if (flag && status.MPI_TAG == kResult) {
            BlockRows b = receiveBlock(status.MPI_SOURCE);
            const size_t k = size_t(
                std::lower_bound(blocks.begin(), blocks.end(), std::pair<size_t, size_t>{b.first, 0}) - blocks.begin());
            const std::lock_guard<std::mutex> lock(mutex);
            done.emplace(k, std::move(b));
        }
        // The blocks that are next in row order, out of the lock, into the sink.
        std::vector<BlockRows> ready;
        {
            const std::lock_guard<std::mutex> lock(mutex);
            if (failure) break;
            for (auto it = done.find(emitted + ready.size()); it != done.end(); it = done.find(emitted + ready.size())) {
                ready.push_back(std::move(it->second));
                done.erase(it);
            }
        }
        for (const BlockRows& b : ready) {
            if (!begun) {
                sink.begin(scene, b.withErrors);
                begun = true;
            }
            emit(b, n, sink);
            rowsDone += b.rows;
            ++emitted;
            if (progress) progress(rowsDone, last - first);
        }
        if (!flag && ready.empty()) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    computer.join();
    if (failure) std::rethrow_exception(failure);  // main's abort then ends the other ranks
    stats.rankReports.push_back(rankReport(method, stats.blocksPerRank[0]));
    for (int r = 1; r < gSize; ++r) stats.rankReports.push_back(receiveReport(r));
    if (!begun) {  // no rows to compute (a finished run resumed): the sink still learns about errors
        BlockRows none;
        BlockCollector collector(none);
        method.run(scene, collector, RowRange{last, last});
        sink.begin(scene, none.withErrors);
    }
    sink.end();
    return stats;
}

}  // namespace ff
