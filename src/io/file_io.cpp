#include "io/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"

namespace ff {

std::string readWholeFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
        const int error = S_ISDIR(st.st_mode) ? 0 : errno;
        ::close(fd);
        throw InputError(path, 0,
                         error ? std::string("cannot open file: ") + std::strerror(error)
                               : std::string("cannot open file: it is a directory"));
    }
    std::string data;
    // The size stat gives where it has one (a pipe or /proc file reads on until the end).
    if (S_ISREG(st.st_mode) && st.st_size > 0) data.reserve(size_t(st.st_size));
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n == 0) break;
        if (n < 0) {
            if (errno == EINTR) continue;
            const int error = errno;
            ::close(fd);
            throw InputError(path, 0, std::string("cannot read file: ") + std::strerror(error));
        }
        data.append(buffer, size_t(n));
    }
    ::close(fd);
    return data;
}

bool writesInPlace(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return false;
    if (S_ISLNK(st.st_mode)) return true;
    return !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    if (!writesInPlace(path_)) tmp_ = path_ + ".tmp";
    fd_ = ::open((tmp_.empty() ? path_ : tmp_).c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw InputError(path_, 0, std::string("cannot write file: ") + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (fd_ < 0) return;
    ::close(fd_);
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFile::write(std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputError(path_, 0, std::string("error while writing file: ") + std::strerror(errno));
        }
        bytes.remove_prefix(size_t(n));
    }
}

void AtomicFile::commit() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
        const int error = errno;
        if (!tmp_.empty()) ::unlink(tmp_.c_str());
        throw InputError(path_, 0, std::string("error while writing file: ") + std::strerror(error));
    }
    if (!tmp_.empty()) moveIntoPlace(tmp_, path_);
}

void moveIntoPlace(const std::string& tmp, const std::string& path) {
    // The old file goes first: renamed over an existing file, ext4 (auto_da_alloc) allocates and starts
    // writing the new data before the rename, ~0.3 ms for a small file (0.4 of the 0.5 ms a small
    // run's output took). The output is as durable as any file written without fsync, which neither
    // this nor View3D asks for: complete or absent, never partial (between the two calls it is absent;
    // an interrupted run leaves the complete temporary).
    if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
        const int error = errno;
        ::unlink(tmp.c_str());
        throw InputError(path, 0, std::string("cannot replace file: ") + std::strerror(error));
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const int error = errno;
        ::unlink(tmp.c_str());
        throw InputError(path, 0, std::string("cannot move file into place: ") + std::strerror(error));
    }
}

}  // namespace ff
