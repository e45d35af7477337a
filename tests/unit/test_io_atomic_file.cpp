// Atomic file output: parents created, old content replaced whole, no temporary left behind, and
// failures reported as VIC_ERROR_IO naming the path.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "io/atomic_file.hpp"
#include "test_io_util.hpp"

namespace vic::test {
namespace {

class AtomicFile : public IoTest {};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void expect_io_error(const std::function<void()>& f, const std::string& prefix) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), VIC_ERROR_IO) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

TEST_F(AtomicFile, CreatesParentsAndWritesTheBytes) {
  const std::string file = path("a/b/c/out.txt");
  const std::string content("line 1\nbinary \0 byte\n", 21);
  write_file_atomic(file, content);
  EXPECT_EQ(read_all(file), content);
}

TEST_F(AtomicFile, ReplacesAndLeavesNoTemporary) {
  const std::string file = path("out.txt");
  write_file_atomic(file, std::string(100000, 'x'));
  write_file_atomic(file, "short");
  EXPECT_EQ(read_all(file), "short");
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "out.txt");
  }
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFile, EmptyContent) {
  write_file_atomic(path("empty"), "");
  EXPECT_TRUE(fs::exists(path("empty")));
  EXPECT_EQ(fs::file_size(path("empty")), 0u);
}

TEST_F(AtomicFile, ParentIsAFile) {
  write("plain", "x");
  expect_io_error([&] { write_file_atomic(path("plain/out.txt"), "y"); }, path("plain"));
  EXPECT_EQ(read_all(path("plain")), "x");
}

TEST_F(AtomicFile, TargetIsAFolder) {
  fs::create_directories(path("folder/inside"));
  expect_io_error([&] { write_file_atomic(path("folder"), "y"); }, path("folder") + ": ");
  EXPECT_TRUE(fs::is_directory(path("folder/inside")));
  for (const auto& entry : fs::directory_iterator(dir_)) EXPECT_EQ(entry.path().filename(), "folder");
}

TEST_F(AtomicFile, MakeDirectories) {
  make_directories(path("x/y/z"));
  EXPECT_TRUE(fs::is_directory(path("x/y/z")));
  make_directories(path("x/y/z"));  // already there: no error
  write("f", "x");
  expect_io_error([&] { make_directories(path("f")); }, path("f") + ": ");
  expect_io_error([&] { make_directories(path("f/sub")); }, path("f/sub") + ": ");
}

}  // namespace
}  // namespace vic::test
