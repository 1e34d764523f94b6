// alm::io::write_atomically on every kind of target: a regular file is
// replaced atomically (temp, fsync, rename) and keeps its permissions; a symbolic link keeps
// being a link and its target is written; a device or a FIFO is written in place, never replaced;
// a directory, a FIFO without a reader, a path with a NUL byte are refused; nothing is left behind.
// A text made in pieces is written in order; a producer that fails leaves the old file as it was.
// Devices are private copies made with mknod (as root), never the system's own /dev/null.
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using alm::io::read_file;
using alm::io::write_atomically;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("alm_io_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  // Only the named entries: no temporary file left over.
  void expect_only(std::initializer_list<std::string> names) const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) {
      ++n;
      EXPECT_NE(std::find(names.begin(), names.end(), e.path().filename().string()), names.end()) << "left behind: " << e.path();
    }
    EXPECT_EQ(n, names.size());
  }
  static std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(AtomicFile, NewAndExistingRegularFiles) {
  write_atomically(file("a.txt"), "one\n");
  EXPECT_EQ(read_file(file("a.txt")), "one\n");
  ::chmod(file("a.txt").c_str(), 0600);
  write_atomically(file("a.txt"), "two\n");
  EXPECT_EQ(read_file(file("a.txt")), "two\n");
  struct stat st {};
  ASSERT_EQ(::stat(file("a.txt").c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0600u);  // the replaced file's permissions are kept
  write_atomically(file("empty"), "");
  EXPECT_EQ(read_file(file("empty")), "");
  expect_only({"a.txt", "empty"});
}

TEST_F(AtomicFile, ASymbolicLinkStaysALinkAndItsTargetIsWritten) {
  write_atomically(file("target.txt"), "old\n");
  fs::create_symlink("target.txt", file("link.txt"));
  write_atomically(file("link.txt"), "new\n");
  EXPECT_TRUE(fs::is_symlink(file("link.txt")));
  EXPECT_EQ(read_file(file("target.txt")), "new\n");
  // a dangling link: its target is created
  fs::create_symlink("later.txt", file("dangling"));
  write_atomically(file("dangling"), "made\n");
  EXPECT_TRUE(fs::is_symlink(file("dangling")));
  EXPECT_EQ(read_file(file("later.txt")), "made\n");
  expect_only({"target.txt", "link.txt", "dangling", "later.txt"});
}

TEST_F(AtomicFile, AFifoIsWrittenInPlaceAndWithoutAReaderRefused) {
  ASSERT_EQ(::mkfifo(file("pipe").c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { write_atomically(file("pipe"), "lost\n"); }).find("no reader"), std::string::npos);
  const int rd = ::open(file("pipe").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(rd, 0);
  write_atomically(file("pipe"), "through the pipe\n");
  char buf[64] = {};
  const ssize_t n = ::read(rd, buf, sizeof buf - 1);
  ::close(rd);
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(std::max<ssize_t>(n, 0))), "through the pipe\n");
  struct stat st {};
  ASSERT_EQ(::stat(file("pipe").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  expect_only({"pipe"});
}

TEST_F(AtomicFile, ADeviceIsWrittenInPlaceNeverReplaced) {
  // private copies of the null (1, 3) and full (1, 7) devices
  if (::mknod(file("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 || ::mknod(file("full").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
    GTEST_SKIP() << "cannot make device nodes here (not root, or a filesystem without devices)";
  }
  write_atomically(file("null"), "into nothing\n");
  const std::string full = error_of([&] { write_atomically(file("full"), "no room\n"); });
  EXPECT_NE(full.find("write failed"), std::string::npos) << full;
  EXPECT_NE(full.find("No space left"), std::string::npos) << full;
  for (const char* name : {"null", "full"}) {
    struct stat st {};
    ASSERT_EQ(::stat(file(name).c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << name << " was replaced";
  }
  expect_only({"null", "full"});
}

TEST_F(AtomicFile, DirectoriesMissingFoldersAndNulBytesAreRefused) {
  fs::create_directories(file("sub"));
  EXPECT_NE(error_of([&] { write_atomically(file("sub"), "x"); }).find("is a directory"), std::string::npos);
  EXPECT_NE(error_of([&] { write_atomically(file("no/such/dir/f"), "x"); }).find("No such file"), std::string::npos);
  const std::string nul = file("out") + std::string(1, '\0') + ".xml";
  EXPECT_NE(error_of([&] { write_atomically(nul, "x"); }).find("NUL byte"), std::string::npos);
  EXPECT_NE(error_of([&] { read_file(nul); }).find("NUL byte"), std::string::npos);
  EXPECT_NE(error_of([&] { read_file(file("sub")); }).find("is a directory"), std::string::npos);
  expect_only({"sub"});
}

TEST_F(AtomicFile, ATextMadeInPiecesIsWrittenInOrderAndAFailedProducerChangesNothing) {
  using Put = std::function<void(std::string_view)>;
  write_atomically(file("m.txt"), alm::io::Producer([](const Put& put) {
                     for (int i = 0; i < 1000; ++i) put(std::to_string(i) + "\n");
                     put("");  // an empty piece is allowed
                   }));
  std::string want;
  for (int i = 0; i < 1000; ++i) want += std::to_string(i) + "\n";
  EXPECT_EQ(read_file(file("m.txt")), want);
  // the producer throws half-way: the old file stays whole and no temporary file is left
  struct Broken : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  EXPECT_THROW(write_atomically(file("m.txt"), alm::io::Producer([](const Put& put) {
                                  put("half of a new text\n");
                                  throw Broken("the model changed under the writer");
                                })),
               Broken);
  EXPECT_EQ(read_file(file("m.txt")), want);
  // and on a new path, nothing at all
  EXPECT_THROW(write_atomically(file("new.txt"), alm::io::Producer([](const Put& put) {
                                  put("x");
                                  throw Broken("no");
                                })),
               Broken);
  expect_only({"m.txt"});
}

}  // namespace
