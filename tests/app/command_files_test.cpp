// A command's files checked against each other before it writes (output_files.hpp), in
// process: which pairs clash, the sentence that names them, and the earlier files
// --record's rotation moves to.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "curtain/app/output_files.hpp"
#include "tests/support/process.hpp"

namespace curtain::app {
namespace {

TEST(RecordingFile, NamesTheEarlierFilesRecordKeepMovesTo) {
  EXPECT_TRUE(recording_file("", 3).moved_to.empty()) << "no --record, no files";
  const CommandFile one = recording_file("/srv/x.pcap", 1);
  EXPECT_EQ(one.option, "--record");
  EXPECT_EQ(one.path, "/srv/x.pcap");
  EXPECT_TRUE(one.written);
  EXPECT_TRUE(one.moved_to.empty()) << "keep = 1 keeps no earlier file";
  EXPECT_EQ(recording_file("/srv/x.pcap", 2).moved_to, std::vector<std::string>{"/srv/x.1.pcap"});
  EXPECT_EQ(recording_file("/srv/x.pcap", 3).moved_to, (std::vector<std::string>{"/srv/x.1.pcap", "/srv/x.2.pcap"}));
}

TEST(ClashingFiles, AWrittenFileThatIsAnotherIsNamedWithBothOptions) {
  const std::string dir = testing::temp_dir("command-files");
  const std::string x = dir + "/x.pcap", y = dir + "/y.json";
  EXPECT_EQ(clashing_files({}), "");
  EXPECT_EQ(clashing_files({{"--config", x}, {"the capture file", x}}), "") << "two reads never clash";
  EXPECT_EQ(clashing_files({{"--record", x, true}, {"--state-out", y, true}}), "");
  EXPECT_EQ(clashing_files({{"--record", x, true}, {"--state-out", ""}}), "") << "an option not given";
  EXPECT_EQ(clashing_files({{"--record", x, true}, {"--state-out", x, true}}),
            "--record and --state-out name the same file (" + x + "); give each its own file");
  EXPECT_EQ(clashing_files({{"--config", x}, {"--state-out", x, true}}),
            "--config and --state-out name the same file (" + x + "); give each its own file")
      << "the read file first, as the options were given";
  const std::string spelt = dir + "/sub/../x.pcap";
  EXPECT_EQ(clashing_files({{"--record", x, true}, {"--state-out", spelt, true}}),
            "--record and --state-out name the same file (" + x + " and " + spelt + "); give each its own file");
}

TEST(ClashingFiles, AFileRecordsRotationMovesToClashesWhicheverOptionComesFirst) {
  const std::string dir = testing::temp_dir("command-files-rotation");
  const std::string x = dir + "/x.pcap", earlier = dir + "/x.2.pcap";
  const std::string said =
      "--record's earlier file " + earlier + " and --state-out name the same file; give each its own file";
  EXPECT_EQ(clashing_files({recording_file(x, 3), {"--state-out", earlier, true}}), said);
  EXPECT_EQ(clashing_files({{"--state-out", earlier, true}, recording_file(x, 3)}), said);
  EXPECT_EQ(clashing_files({{"--state-out", earlier, true}, recording_file(x, 2)}), "") << "keep = 2 moves only to x.1";
}

}  // namespace
}  // namespace curtain::app
