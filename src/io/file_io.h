// Whole-file reads and atomic writes on POSIX calls: a small run's input and output are a few
// kilobytes, where the first std::ifstream / std::ofstream of a process costs 0.3-0.5 ms (its locale
// and buffers set up) against ~20 µs for open, read or write, and close.
#pragma once
#include <string>
#include <string_view>

namespace ff {

// The file's bytes; throws InputError(path, 0, ...) where it cannot be opened (a directory included) or
// read.
std::string readWholeFile(const std::string& path);

// Whether `path` is written in place rather than through a temporary and a rename: a symbolic link
// (/dev/stdout, or a link the user made: written through, not replaced) and an existing device, FIFO
// or socket (/dev/null, a named pipe). A rename over those would replace the link or the device with a
// regular file.
bool writesInPlace(const std::string& path);

// A file written beside `path` (path + ".tmp") and renamed into place by commit(), so a failed or
// interrupted write leaves no output file (the destructor removes the temporary); where
// writesInPlace(path), `path` itself. Throws InputError naming `path`.
class AtomicFile {
public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    void write(std::string_view bytes);
    void commit();

private:
    std::string path_, tmp_;  // tmp_ empty where the file is written in place
    int fd_ = -1;
};

// Renames `tmp` to `path`, the old `path` removed first (see file_io.cpp); on failure removes `tmp`
// and throws InputError naming `path`.
void moveIntoPlace(const std::string& tmp, const std::string& path);

}  // namespace ff
