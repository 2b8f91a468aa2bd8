// write_file_atomic and AppendFile (engine/platform/File.h): a failed write reports itself and leaves
// the old file and no temporary; a good one replaces the file whole.
#include "engine/platform/File.h"

#include "tests/platform/TempDir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <sys/stat.h>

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

// The one reader of every input file: each rule refuses with its own reason, never the contents.
TEST(File, ReadInputFileRefusesByRule) {
    const fs::path dir = test::fresh_dir("read-input");
    const std::vector<fs::path> roots = canonical_roots(std::vector<fs::path>{dir / "in"});
    fs::create_directories(dir / "in" / "folder");
    std::ofstream(dir / "in" / "ok.txt") << "hello";
    std::ofstream(dir / "in" / "big.txt") << std::string(2000, 'x');
    std::ofstream(dir / "secret.txt") << "secret";
    fs::create_symlink(dir / "secret.txt", dir / "in" / "link.txt");
    ASSERT_EQ(::mkfifo((dir / "in" / "fifo").c_str(), 0600), 0);
    const InputRules rules{.max_bytes = 1000, .roots = roots};

    const InputFile ok = read_input_file(dir / "in" / "ok.txt", rules);
    EXPECT_TRUE(ok.ok()) << ok.reason;
    EXPECT_EQ(ok.bytes, "hello");
    const auto refused = [&](const fs::path& p, InputRefusal why, const std::string& reason) {
        const InputFile f = read_input_file(p, rules);
        EXPECT_EQ(f.refusal, why) << p << ": " << f.reason;
        EXPECT_NE(f.reason.find(reason), std::string::npos) << p << ": " << f.reason;
        EXPECT_TRUE(f.bytes.empty());
        EXPECT_EQ(f.reason.find("secret"), std::string::npos) << f.reason;
    };
    refused(dir / "in" / "missing.txt", InputRefusal::not_found, "does not exist");
    refused(dir / "in" / "big.txt", InputRefusal::too_large, "is larger than 1000 bytes");
    refused(dir / "in" / "folder", InputRefusal::not_regular, "is a folder");
    refused(dir / "in" / "fifo", InputRefusal::not_regular, "is a FIFO"); // returns at once
    refused(dir / "secret.txt", InputRefusal::outside_roots, "lies outside");
    refused(dir / "in" / ".." / "secret.txt", InputRefusal::outside_roots, "lies outside");
    refused(dir / "in" / "link.txt", InputRefusal::outside_roots, "once its links are resolved");
    refused("/dev/zero", InputRefusal::outside_roots, "lies outside");
    // Without roots only the file's kind and size count: a device is refused, not read forever.
    const InputFile zero = read_input_file("/dev/zero", {.max_bytes = 1000});
    EXPECT_EQ(zero.refusal, InputRefusal::not_regular) << zero.reason;
    EXPECT_TRUE(check_input_file(dir / "in" / "ok.txt", rules).ok());
    EXPECT_TRUE(check_input_file(dir / "in" / "ok.txt", rules).bytes.empty());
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
