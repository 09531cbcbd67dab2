// io/file_io.h: whole-file reads and the atomic writes every output goes through.
#include "io/file_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "core/error.h"
#include "io/scene_loader.h"
#include "support/test_support.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(FileIo, ReadsWholeFilesAndNamesWhatItCannotRead) {
    const fs::path dir = test::makeTempDir("ff-file-io");
    const std::string big(200000, 'x');  // more than one read of the 64 KB buffer
    { std::ofstream(dir / "big.txt", std::ios::binary) << big << "end"; }
    EXPECT_EQ(readWholeFile((dir / "big.txt").string()), big + "end");
    { std::ofstream(dir / "empty.txt"); }
    EXPECT_EQ(readWholeFile((dir / "empty.txt").string()), "");
    const std::string missing = test::inputErrorOf([&] { readWholeFile((dir / "none.vs3").string()); });
    EXPECT_NE(missing.find("none.vs3"), std::string::npos) << missing;
    EXPECT_NE(missing.find("cannot open file"), std::string::npos) << missing;
    const std::string directory = test::inputErrorOf([&] { readWholeFile(dir.string()); });
    EXPECT_NE(directory.find("it is a directory"), std::string::npos) << directory;
    fs::remove_all(dir);
}

TEST(FileIo, AtomicFileReplacesOnlyOnCommit) {
    const fs::path dir = test::makeTempDir("ff-file-io");
    const std::string path = (dir / "out.txt").string();
    { std::ofstream(path) << "old"; }
    {
        AtomicFile file(path);
        file.write("new ");
        file.write("content");
        EXPECT_EQ(contents(path), "old");  // untouched until commit
        file.commit();
    }
    EXPECT_EQ(contents(path), "new content");
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    {
        AtomicFile abandoned(path);  // an interrupted write: no commit
        abandoned.write("partial");
    }
    EXPECT_EQ(contents(path), "new content");
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    // A directory where the output should go: an error naming it, no temporary left behind.
    fs::create_directory(dir / "taken");
    const std::string taken = (dir / "taken").string();
    const std::string message = test::inputErrorOf([&] {
        AtomicFile file(taken);
        file.write("x");
        file.commit();
    });
    EXPECT_NE(message.find("taken"), std::string::npos) << message;
    EXPECT_TRUE(fs::is_directory(taken));
    EXPECT_FALSE(fs::exists(taken + ".tmp"));
    // A folder that does not exist: the error comes at once.
    EXPECT_NE(test::inputErrorOf([&] { AtomicFile file((dir / "no" / "out.txt").string()); }).find("cannot write file"),
              std::string::npos);
    fs::remove_all(dir);
}

// A symbolic link (/dev/stdout is one) and a FIFO are written through, not replaced by a regular file:
// a rename over them would break the link or the pipe (as root, /dev/stdout itself).
TEST(FileIo, LinksAndPipesAreWrittenInPlace) {
    const fs::path dir = test::makeTempDir("ff-file-io");
    const std::string target = (dir / "target.txt").string(), link = (dir / "link.txt").string();
    fs::create_symlink(target, link);
    EXPECT_TRUE(writesInPlace(link));
    EXPECT_FALSE(writesInPlace(target));  // not there yet: written through a temporary
    {
        AtomicFile file(link);
        file.write("through the link");
        file.commit();
    }
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(contents(target), "through the link");
    writeFileAtomically(link, [](std::ostream& out) { out << "by a stream"; });
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(contents(target), "by a stream");
    EXPECT_FALSE(fs::exists(link + ".tmp"));

    const std::string fifo = (dir / "pipe").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_TRUE(writesInPlace(fifo));
    std::string got;
    std::thread reader([&] { got = contents(fifo); });  // opening either end waits for the other
    {
        AtomicFile file(fifo);
        file.write("down the pipe");
        file.commit();
    }
    reader.join();
    EXPECT_EQ(got, "down the pipe");
    EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace ff
