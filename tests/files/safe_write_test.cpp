// util::write_file and util::same_file on real files: links planted beside the target,
// links to the target, modes, devices, FIFOs and directories.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <thread>

#include "curtain/util/safe_write.hpp"
#include "tests/support/process.hpp"

namespace curtain::files {
namespace {

using testing::read_file;

class SafeWrite : public ::testing::Test {
 protected:
  std::string dir_ = testing::unique_path("safe-write", "dir");
  void SetUp() override { std::filesystem::create_directories(dir_); }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  static mode_t mode_of(const std::string& path) {
    struct stat st {};
    return stat(path.c_str(), &st) == 0 ? st.st_mode : 0;
  }
  static bool is_link(const std::string& path) {
    struct stat st {};
    return lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
  }
};

TEST_F(SafeWrite, ANewFileGetsTheUmasksModeAndNoTemporaryIsLeft) {
  std::string error;
  ASSERT_TRUE(util::write_file(at("state.json"), "{}\n", error)) << error;
  EXPECT_EQ(read_file(at("state.json")), "{}\n");
  const mode_t mask = umask(0);
  umask(mask);
  EXPECT_EQ(mode_of(at("state.json")) & 0777, 0666u & ~mask);
  EXPECT_EQ(names(), std::vector<std::string>{"state.json"});
}

TEST_F(SafeWrite, AnExistingFileKeepsItsModeAndIsReplacedWhole) {
  put(at("site.toml"), "a long old text that is longer than the new one\n");
  chmod(at("site.toml").c_str(), 0604);
  std::string error;
  ASSERT_TRUE(util::write_file(at("site.toml"), "new\n", error)) << error;
  EXPECT_EQ(read_file(at("site.toml")), "new\n");
  EXPECT_EQ(mode_of(at("site.toml")) & 07777, 0604u);
}

TEST_F(SafeWrite, AReadOnlyFileIsLeftAloneEvenForRoot) {
  put(at("kept.json"), "kept\n");
  chmod(at("kept.json").c_str(), 0444);
  std::string error;
  EXPECT_FALSE(util::write_file(at("kept.json"), "new\n", error));
  EXPECT_NE(error.find("cannot write " + at("kept.json") + ": it is read-only"), std::string::npos) << error;
  EXPECT_EQ(read_file(at("kept.json")), "kept\n");
  EXPECT_EQ(names(), std::vector<std::string>{"kept.json"});
}

TEST_F(SafeWrite, LinksPlantedAtPredictableNamesAreNeverFollowed) {
  put(at("victim"), "precious\n");
  for (const char* name : {"out.json.tmp", ".out.json.tmp", "out.json~", ".out.json.swp"}) {
    ASSERT_EQ(symlink(at("victim").c_str(), at(name).c_str()), 0);
  }
  std::string error;
  ASSERT_TRUE(util::write_file(at("out.json"), "{}\n", error)) << error;
  EXPECT_EQ(read_file(at("victim")), "precious\n");
  EXPECT_EQ(read_file(at("out.json")), "{}\n");
  EXPECT_EQ(names(), (std::vector<std::string>{".out.json.swp", ".out.json.tmp", "out.json", "out.json.tmp",
                                               "out.json~", "victim"}));
}

TEST_F(SafeWrite, ALinkIsWrittenThroughToItsTargetAndStaysALink) {
  std::filesystem::create_directories(at("real"));
  put(at("real/site.toml"), "old\n");
  chmod(at("real/site.toml").c_str(), 0640);
  ASSERT_EQ(symlink("real/site.toml", at("hop").c_str()), 0);
  ASSERT_EQ(symlink(at("hop").c_str(), at("site.toml").c_str()), 0);  // a chain of two
  std::string error;
  ASSERT_TRUE(util::write_file(at("site.toml"), "new\n", error)) << error;
  EXPECT_EQ(read_file(at("real/site.toml")), "new\n");
  EXPECT_TRUE(is_link(at("site.toml")));
  EXPECT_TRUE(is_link(at("hop")));
  EXPECT_EQ(mode_of(at("real/site.toml")) & 07777, 0640u);
  EXPECT_EQ(util::write_target(at("site.toml")), std::filesystem::canonical(at("real/site.toml")).string());
  // A dangling link: its target is created.
  ASSERT_EQ(symlink("real/later.json", at("later.json").c_str()), 0);
  ASSERT_TRUE(util::write_file(at("later.json"), "{}\n", error)) << error;
  EXPECT_EQ(read_file(at("real/later.json")), "{}\n");
  EXPECT_TRUE(is_link(at("later.json")));
}

TEST_F(SafeWrite, ALoopOfLinksOrADirectoryIsRefusedWithAReason) {
  ASSERT_EQ(symlink(at("b").c_str(), at("a").c_str()), 0);
  ASSERT_EQ(symlink(at("a").c_str(), at("b").c_str()), 0);
  std::string error;
  EXPECT_FALSE(util::write_file(at("a"), "x", error));
  EXPECT_NE(error.find("symbolic links loop"), std::string::npos) << error;
  std::filesystem::create_directories(at("d"));
  EXPECT_FALSE(util::write_file(at("d"), "x", error));
  EXPECT_NE(error.find("it is a directory"), std::string::npos) << error;
  EXPECT_FALSE(util::write_file(at("missing/x"), "x", error));
  EXPECT_NE(error.find("cannot create a temporary file beside it"), std::string::npos) << error;
  EXPECT_TRUE(std::filesystem::is_directory(at("d")));
}

TEST_F(SafeWrite, ADeviceIsWrittenInPlaceNeverRenamedOver) {
  std::string error;
  ASSERT_TRUE(util::write_file("/dev/null", "ignored", error)) << error;
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));
  EXPECT_FALSE(std::filesystem::exists("/dev/.null.tmp"));
}

TEST_F(SafeWrite, AFifoIsWrittenInPlaceAndOneNobodyReadsIsAnErrorNotAHang) {
  ASSERT_EQ(mkfifo(at("pipe").c_str(), 0600), 0);
  std::string error;
  EXPECT_FALSE(util::write_file(at("pipe"), "x", error));
  EXPECT_NE(error.find("a FIFO that nobody reads"), std::string::npos) << error;
  const int reader = open(at("pipe").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  ASSERT_TRUE(util::write_file(at("pipe"), "through\n", error)) << error;
  char got[16] = {};
  EXPECT_EQ(read(reader, got, sizeof got), 8);
  EXPECT_STREQ(got, "through\n");
  close(reader);
  struct stat st {};
  ASSERT_EQ(lstat(at("pipe").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST_F(SafeWrite, WriteProblemTellsWhatWouldFailWithoutCreatingAnything) {
  EXPECT_EQ(util::write_problem(at("new.csv")), "");
  put(at("old.csv"), "old\n");
  EXPECT_EQ(util::write_problem(at("old.csv")), "");
  chmod(at("old.csv").c_str(), 0444);
  EXPECT_NE(util::write_problem(at("old.csv")).find("it is read-only"), std::string::npos);
  EXPECT_NE(util::write_problem(at("missing/new.csv")).find("cannot create a temporary file beside it"),
            std::string::npos);
  std::filesystem::create_directories(at("d"));
  EXPECT_NE(util::write_problem(at("d")).find("it is a directory"), std::string::npos);
  EXPECT_EQ(util::write_problem("/dev/null"), "");
  EXPECT_EQ(names(), (std::vector<std::string>{"d", "old.csv"}));
  EXPECT_EQ(read_file(at("old.csv")), "old\n");
}

TEST_F(SafeWrite, SameFileSeesSpellingsLinksAndHardLinks) {
  put(at("x.pcap"), "recording");
  ASSERT_EQ(symlink("x.pcap", at("link.pcap").c_str()), 0);
  ASSERT_EQ(link(at("x.pcap").c_str(), at("hard.pcap").c_str()), 0);
  std::filesystem::create_directories(at("sub"));
  EXPECT_TRUE(util::same_file(at("x.pcap"), at("x.pcap")));
  EXPECT_TRUE(util::same_file(at("x.pcap"), at("sub/../x.pcap")));
  EXPECT_TRUE(util::same_file(at("x.pcap"), dir_ + "//./x.pcap"));
  EXPECT_TRUE(util::same_file(at("x.pcap"), at("link.pcap")));
  EXPECT_TRUE(util::same_file(at("x.pcap"), at("hard.pcap")));
  EXPECT_FALSE(util::same_file(at("x.pcap"), at("y.pcap")));
  // Neither exists yet: the same place once normalised, through a linked directory too.
  ASSERT_EQ(symlink("sub", at("sublink").c_str()), 0);
  EXPECT_TRUE(util::same_file(at("new.json"), at("sub/../new.json")));
  EXPECT_TRUE(util::same_file(at("sub/new.json"), at("sublink/new.json")));
  EXPECT_FALSE(util::same_file(at("new.json"), at("sub/new.json")));
  // A dangling link and the file it will create.
  ASSERT_EQ(symlink("sub/made.json", at("dangling.json").c_str()), 0);
  EXPECT_TRUE(util::same_file(at("dangling.json"), at("sub/made.json")));
  // A character device keeps nothing a second writer could destroy.
  EXPECT_FALSE(util::same_file("/dev/null", "/dev/null"));
}

}  // namespace
}  // namespace curtain::files
