// write_file_atomic and AppendFile (engine/platform/File.h): a failed write reports itself and leaves
// the old file and no temporary; a good one replaces the file whole.
#include "engine/platform/File.h"

#include "tests/platform/TempDir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace shroud::platform {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}


// The one check that confines graph includes, glTF buffers and a graph's shaders to their folders.
TEST(File, IsWithinComparesWholePathElements) {
    EXPECT_TRUE(is_within("/a/b/c.toml", "/a/b"));
    EXPECT_TRUE(is_within("/a/b/c/d.toml", "/a/b/"));
    EXPECT_TRUE(is_within("/a/b", "/a/b"));
    EXPECT_FALSE(is_within("/a/bc/d.toml", "/a/b")); // a sibling that shares a prefix
    EXPECT_FALSE(is_within("/a", "/a/b"));
    EXPECT_FALSE(is_within("/etc/passwd", "/a/b"));
}

TEST(File, AtomicWriteReplacesWholeOrNotAtAll) {
    const fs::path dir = test::fresh_dir("atomic");
    const std::string path = (dir / "out.csv").string();
    std::string error;
    ASSERT_TRUE(write_file_atomic(path, "first\n", &error)) << error;
    EXPECT_EQ(slurp(path), "first\n");
    const std::string big(1 << 20, 'x');
    ASSERT_TRUE(write_file_atomic(path, big, &error)) << error;
    EXPECT_EQ(slurp(path), big);
    // A folder that does not exist: an error naming the file, nothing created.
    const std::string missing = (dir / "no" / "such.csv").string();
    EXPECT_FALSE(write_file_atomic(missing, "x", &error));
    EXPECT_EQ(error.rfind(missing + ": cannot write: ", 0), 0u) << error;
    // The target is a folder: rename fails, the temporary is removed, the folder stays.
    fs::create_directories(dir / "a_folder" / "inside");
    EXPECT_FALSE(write_file_atomic((dir / "a_folder").string(), "x", &error));
    EXPECT_TRUE(fs::is_directory(dir / "a_folder"));
    for (const fs::directory_entry& f : fs::directory_iterator(dir))
        EXPECT_EQ(f.path().filename().string().find(".tmp-"), std::string::npos) << f.path();
}

TEST(File, AppendFileKeepsEveryLineAndReportsFailures) {
    const fs::path dir = test::fresh_dir("append");
    const std::string path = (dir / "log.csv").string();
    std::string error;
    {
        AppendFile f;
        ASSERT_TRUE(f.open(path, &error)) << error;
        ASSERT_TRUE(f.append("a,b\n", &error)) << error;
        ASSERT_TRUE(f.append("1,2\n", &error)) << error;
        EXPECT_EQ(slurp(path), "a,b\n1,2\n") << "each line is on disk as soon as it is appended";
        EXPECT_TRUE(f.close(&error)) << error;
        EXPECT_FALSE(f.append("3,4\n", &error)) << "closed";
    }
    AppendFile bad;
    EXPECT_FALSE(bad.open((dir / "no" / "log.csv").string(), &error));
    EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
    EXPECT_FALSE(bad.append("x\n", &error));
}

} // namespace
} // namespace shroud::platform
