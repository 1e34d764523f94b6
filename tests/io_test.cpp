// alm::io::write_atomically on every kind of target: a regular file is
// replaced atomically (temp, fsync, rename) and keeps its permissions; a symbolic link keeps
// being a link and its target is written; a device or a FIFO is written in place, never replaced;
// a directory, a FIFO without a reader, a path with a NUL byte are refused; nothing is left behind.
// A text made in pieces is written in order; a producer that fails leaves the old file as it was.
// Devices are private copies made with mknod (as root), never the system's own /dev/null.
#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <random>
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

// A model's text stored gzip-compressed: the same bytes every time, about a third of the text,
// read back exactly by ALM and by the system's gzip; a plain file passes through read_text; a
// stream cut short, damaged or followed by more is refused naming the file.
TEST_F(AtomicFile, AModelStoredCompressedIsReadBackExactlyAndDamageIsNamed) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::string text = "alm-lwpr 3\n";
  char buf[32];
  while (text.size() < (3u << 20)) {  // lines of shortest round-trip decimals, as a model's
    text += "c";
    for (int i = 0; i < 6; ++i) text += " " + std::string(buf, std::to_chars(buf, buf + sizeof buf, u(rng)).ptr);
    text += "\n";
  }
  const std::string z = alm::io::gzip(text);
  EXPECT_TRUE(alm::io::is_gzip(z));
  EXPECT_FALSE(alm::io::is_gzip(text));
  EXPECT_EQ(alm::io::gzip(text), z);  // no time or name in it
  EXPECT_LT(z.size(), text.size() / 2) << z.size() << " of " << text.size();
  EXPECT_EQ(alm::io::gunzip(z, "m"), text);
  EXPECT_EQ(alm::io::gunzip(alm::io::gzip(""), "m"), "");
  EXPECT_GE(std::count(z.begin(), z.end(), static_cast<char>(0x1f)), 3);  // members of 1 MiB each, read as one stream
  // on disk: compress_file replaces the text by its gzip (once), read_text gives the text back,
  // and so does the system's gzip
  write_atomically(file("plain.alm"), text);
  EXPECT_EQ(alm::io::read_text(file("plain.alm")), text);
  write_atomically(file("m.alm"), text);
  alm::io::compress_file(file("m.alm"));
  EXPECT_EQ(read_file(file("m.alm")), z);
  alm::io::compress_file(file("m.alm"));
  EXPECT_EQ(read_file(file("m.alm")), z);
  EXPECT_EQ(alm::io::read_text(file("m.alm")), text);
  ASSERT_EQ(std::system(("gzip -dc < " + file("m.alm") + " > " + file("by-gzip")).c_str()), 0);
  EXPECT_EQ(read_file(file("by-gzip")), text);
  // damage, named with the file
  write_atomically(file("cut.alm"), z.substr(0, z.size() / 2));
  EXPECT_NE(error_of([&] { (void)alm::io::read_text(file("cut.alm")); }).find(file("cut.alm") + ": a gzip stream that is cut short"), std::string::npos)
      << error_of([&] { (void)alm::io::read_text(file("cut.alm")); });
  std::string flipped = z;
  flipped[z.size() - 6] = static_cast<char>(flipped[z.size() - 6] ^ 0x20);  // in its CRC-32
  write_atomically(file("flipped.alm"), flipped);
  EXPECT_NE(error_of([&] { (void)alm::io::read_text(file("flipped.alm")); }).find(file("flipped.alm") + ": a gzip stream that is damaged"),
            std::string::npos)
      << error_of([&] { (void)alm::io::read_text(file("flipped.alm")); });
  write_atomically(file("more.alm"), z + "end\n");
  EXPECT_NE(error_of([&] { (void)alm::io::read_text(file("more.alm")); }).find("4 bytes after the end of its gzip stream"), std::string::npos)
      << error_of([&] { (void)alm::io::read_text(file("more.alm")); });
}

}  // namespace
