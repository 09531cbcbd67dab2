#include "io/stream_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/file_io.h"
#include "io/matrix_writer.h"

namespace ff {

namespace {

[[noreturn]] void ioError(const std::string& path, const std::string& what) {
    throw InputError(path, 0, what + ": " + std::strerror(errno));
}

void writeAll(int fd, const std::string& path, const void* data, size_t bytes) {
    const char* p = static_cast<const char*>(data);
    while (bytes > 0) {
        const ssize_t k = ::write(fd, p, bytes);
        if (k < 0) {
            if (errno == EINTR) continue;
            ioError(path, "cannot write");
        }
        p += k;
        bytes -= size_t(k);
    }
}

// The first key (dotted path) where two identities differ, with both values.
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b, const std::string& at = "") {
    if (a.is_object() && b.is_object()) {
        for (const auto& [k, v] : a.items()) {
            const std::string key = at.empty() ? k : at + "." + k;
            if (!b.contains(k)) return key + " is " + v.dump() + " there and absent here";
            const std::string d = firstDifference(v, b.at(k), key);
            if (!d.empty()) return d;
        }
        for (const auto& [k, v] : b.items())
            if (!a.contains(k)) return (at.empty() ? k : at + "." + k) + " is absent there and " + v.dump() + " here";
        return "";
    }
    if (a == b) return "";
    return (at.empty() ? std::string("the identity") : at) + " is " + a.dump() + " there and " + b.dump() + " here";
}

}  // namespace

std::string streamPartialDirectory(const std::string& path) { return path + ".partial"; }

StreamWriter::StreamWriter(std::string path, StreamFormat format, nlohmann::json identity, size_t rowsPerBlock,
                           bool resume, std::vector<double> areas, std::function<void(const StreamParts&)> finishHdf5)
    : format_(format), rowsPerBlock_(std::max<size_t>(rowsPerBlock, 1)), finishHdf5_(std::move(finishHdf5)) {
    namespace fs = std::filesystem;
    parts_.path = std::move(path);
    parts_.directory = streamPartialDirectory(parts_.path);
    parts_.identity = std::move(identity);
    parts_.identity["rows_per_block"] = rowsPerBlock_;
    parts_.identity["stream_format"] = format_ == StreamFormat::Hdf5 ? "hdf5" : "mtx";
    parts_.areas = std::move(areas);
    // One run at a time per output: a lock beside the partial directory, held until the run ends.
    lockPath_ = parts_.directory + ".lock";
    lockFd_ = ::open(lockPath_.c_str(), O_RDWR | O_CREAT, 0644);
    if (lockFd_ < 0) ioError(lockPath_, "cannot create the lock of the output");
    if (::flock(lockFd_, LOCK_EX | LOCK_NB) != 0)
        throw InputError(parts_.path, 0, "another run is writing this output now (" + lockPath_ + " is locked)");
    const fs::path journal = fs::path(parts_.directory) / "journal.json";
    std::error_code ec;
    if (resume && fs::exists(journal, ec)) {
        nlohmann::json j;
        try {
            std::ifstream in(journal);
            j = nlohmann::json::parse(in);
        } catch (const std::exception& e) {
            throw InputError(journal.string(), 0, std::string("cannot read the journal of the run to resume: ") + e.what());
        }
        const std::string d = firstDifference(j.at("identity"), parts_.identity);
        if (!d.empty())
            throw InputError(parts_.directory, 0,
                             "was started by another run (" + d +
                                 "): resume it with the same command, or start again without resuming");
        resumeRow_ = j.at("rows_done").get<size_t>();
        parts_.nonzeros = j.at("nonzeros").get<uint64_t>();
        parts_.minRowSum = j.at("min_row_sum").get<double>();
        parts_.maxRowSum = j.at("max_row_sum").get<double>();
        parts_.minEntry = j.at("min_entry").get<double>();
        journalSizes_ = j.at("sizes");
        return;
    }
    fs::remove_all(parts_.directory, ec);
    fs::create_directories(parts_.directory, ec);
    if (ec || !fs::is_directory(parts_.directory))
        throw InputError(parts_.directory, 0, "cannot create the directory of the output in progress: " + ec.message());
}

StreamWriter::~StreamWriter() {
    closeFiles();
    if (lockFd_ >= 0) ::close(lockFd_);
}

void StreamWriter::closeFiles() {
    for (File& f : files_)
        if (f.fd >= 0) {
            ::close(f.fd);
            f.fd = -1;
        }
}

void StreamWriter::openFiles(bool keep) {
    files_.clear();
    if (format_ == StreamFormat::MatrixMarket) {
        files_.push_back(File{"body.mtx"});
    } else {
        files_.push_back(File{"indices.bin"});
        files_.push_back(File{"data.bin"});
        files_.push_back(File{"indptr.bin"});
        if (parts_.withErrors) files_.push_back(File{"error.bin"});
    }
    for (File& f : files_) {
        if (keep) {
            if (!journalSizes_.contains(f.name))
                throw InputError(parts_.directory, 0, "its journal does not list " + f.name + ": start again without resuming");
            f.size = journalSizes_.at(f.name).get<uint64_t>();
        }
        const std::string p = parts_.directory + "/" + f.name;
        f.fd = ::open(p.c_str(), keep ? O_RDWR : (O_RDWR | O_CREAT | O_TRUNC), 0644);
        if (f.fd < 0) ioError(p, keep ? "cannot reopen the output in progress" : "cannot create");
        // A resumed file is cut back to its size at the last complete block.
        if (keep && ::ftruncate(f.fd, off_t(f.size)) != 0) ioError(p, "cannot cut back");
        if (::lseek(f.fd, 0, SEEK_END) < 0) ioError(p, "cannot seek");
        if (!keep) f.size = 0;
    }
}

void StreamWriter::append(File& f, const void* data, size_t bytes) {
    writeAll(f.fd, parts_.directory + "/" + f.name, data, bytes);
    f.size += bytes;
}

void StreamWriter::begin(const Scene& scene, bool withErrors) {
    parts_.n = scene.patches.size();
    parts_.withErrors = withErrors && format_ == StreamFormat::Hdf5;
    FF_CHECK(parts_.areas.size(), ==, parts_.n);
    openFiles(resumeRow_ > 0);
    if (resumeRow_ == 0 && format_ == StreamFormat::Hdf5) {
        const uint64_t zero = 0;
        append(files_[2], &zero, sizeof zero);  // indptr[0]
    }
    nextRow_ = resumeRow_;
    if (resumeRow_ == 0) writeJournal();
}

void StreamWriter::put(const RowView& row) {
    FF_CHECK(row.row, ==, nextRow_);
    const size_t n = parts_.n;
    double sum = 0.0;
    size_t stored = 0;
    for (size_t k = 0; k < row.values.size(); ++k) {
        const double v = row.values[k];
        sum += v;
        if (row.dense() && v == 0.0) continue;  // a sparse row's stored entries are kept as given
        const uint32_t j = row.dense() ? uint32_t(k) : row.columns[k];
        ++stored;
        parts_.minEntry = std::min(parts_.minEntry, v);
        if (format_ == StreamFormat::MatrixMarket) {
            appendMatrixMarketEntry(buffer_, row.row, j, v);
        } else {
            indices_.push_back(j);
            data_.push_back(v);
            if (parts_.withErrors) errors_.push_back(row.errors.empty() ? 0.0 : row.errors[k]);
        }
    }
    if (stored < n) parts_.minEntry = std::min(parts_.minEntry, 0.0);
    parts_.minRowSum = std::min(parts_.minRowSum, sum);
    parts_.maxRowSum = std::max(parts_.maxRowSum, sum);
    parts_.nonzeros += stored;
    if (format_ == StreamFormat::Hdf5) indptr_.push_back(parts_.nonzeros);
    ++nextRow_;
    if (nextRow_ % rowsPerBlock_ == 0 || nextRow_ == n) commitBlock();
}

void StreamWriter::commitBlock() {
    if (format_ == StreamFormat::MatrixMarket) {
        append(files_[0], buffer_.data(), buffer_.size());
        buffer_.clear();
    } else {
        append(files_[0], indices_.data(), indices_.size() * sizeof(uint32_t));
        append(files_[1], data_.data(), data_.size() * sizeof(double));
        append(files_[2], indptr_.data(), indptr_.size() * sizeof(uint64_t));
        if (parts_.withErrors) append(files_[3], errors_.data(), errors_.size() * sizeof(double));
        indices_.clear();
        data_.clear();
        indptr_.clear();
        errors_.clear();
    }
    for (File& f : files_)
        if (::fsync(f.fd) != 0) ioError(parts_.directory + "/" + f.name, "cannot sync");
    writeJournal();
}

void StreamWriter::writeJournal() {
    nlohmann::json j;
    j["identity"] = parts_.identity;
    j["rows_done"] = nextRow_;
    j["rows"] = parts_.n;
    j["nonzeros"] = parts_.nonzeros;
    j["min_row_sum"] = parts_.minRowSum;
    j["max_row_sum"] = parts_.maxRowSum;
    j["min_entry"] = parts_.minEntry;
    nlohmann::json sizes = nlohmann::json::object();
    for (const File& f : files_) sizes[f.name] = f.size;
    j["sizes"] = sizes;
    const std::string text = j.dump(1) + "\n";
    const std::string path = parts_.directory + "/journal.json", tmp = path + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) ioError(tmp, "cannot write the journal");
    writeAll(fd, tmp, text.data(), text.size());
    if (::fsync(fd) != 0) ioError(tmp, "cannot sync the journal");
    ::close(fd);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) ioError(path, "cannot move the journal into place");
}

void StreamWriter::end() {
    FF_CHECK(nextRow_, ==, parts_.n);
    closeFiles();
    if (parts_.n == 0) parts_.minRowSum = parts_.maxRowSum = parts_.minEntry = 0.0;
    // A link or a device (/dev/stdout) is written in place: a rename would replace it (io/file_io.h).
    const bool inPlace = writesInPlace(parts_.path);
    const std::string tmp = inPlace ? parts_.path : parts_.path + ".tmp";
    if (format_ == StreamFormat::MatrixMarket) {
        const int out = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0) ioError(tmp, "cannot write file");
        const std::string head = matrixMarketHeader(parts_.n, parts_.nonzeros);
        writeAll(out, tmp, head.data(), head.size());
        const std::string body = parts_.directory + "/body.mtx";
        const int in = ::open(body.c_str(), O_RDONLY);
        if (in < 0) ioError(body, "cannot read the output in progress");
        std::vector<char> chunk(size_t(1) << 20);
        for (;;) {
            const ssize_t k = ::read(in, chunk.data(), chunk.size());
            if (k < 0) {
                if (errno == EINTR) continue;
                ioError(body, "cannot read the output in progress");
            }
            if (k == 0) break;
            writeAll(out, tmp, chunk.data(), size_t(k));
        }
        ::close(in);
        if (!inPlace && ::fsync(out) != 0) ioError(tmp, "cannot sync");  // a pipe cannot be synced
        ::close(out);
        if (!inPlace && std::rename(tmp.c_str(), parts_.path.c_str()) != 0)
            ioError(parts_.path, "cannot move file into place");
    } else {
        FF_CHECK(bool(finishHdf5_), ==, true);
        finishHdf5_(parts_);
    }
    std::error_code ec;
    std::filesystem::remove_all(parts_.directory, ec);
    std::filesystem::remove(lockPath_, ec);
    ended_ = true;
}

}  // namespace ff
