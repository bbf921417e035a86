// The log's one promise about text: whatever a message holds, it is written as one line
// of printable ASCII, so a name from outside can neither split a line nor reach the
// terminal as a control sequence.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "curtain/util/logger.hpp"

namespace curtain::app {
namespace {

// What a util::Logger writing into memory has written.
class LogCapture {
 public:
  LogCapture() : file_(open_memstream(&buffer_, &size_)), log_(util::LogLevel::debug, file_) {}
  ~LogCapture() {
    std::fclose(file_);
    std::free(buffer_);
  }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;
  util::Logger& log() { return log_; }
  std::string text() {
    std::fflush(file_);
    return std::string(buffer_, size_);
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* file_;
  util::Logger log_;
};

// The message part of a line: after "<stamp> <level> curtain: ".
std::string message_of(const std::string& line) { return line.substr(line.find(" curtain: ") + 10); }

TEST(Logger, EveryByteOutsidePrintableAsciiIsEscapedAndTheLineStaysOne) {
  LogCapture capture;
  using namespace std::string_literals;  // the NUL stays inside the string
  const std::string hostile = "id \x1b[2J\x07 a\nb\r\tc \x00 d\x7f \xc2\x9b \xe2\x86\x92 \\x41"s;
  capture.log().warn("source entered: " + hostile);
  const std::string text = capture.text();
  ASSERT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find('\n'), text.size() - 1) << "one line: " << text;
  for (const char ch : text.substr(0, text.size() - 1)) {
    EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << "byte " << static_cast<int>(static_cast<unsigned char>(ch));
  }
  EXPECT_EQ(message_of(text.substr(0, text.size() - 1)),
            "source entered: id \\x1b[2J\\x07 a\\nb\\r\\tc \\x00 d\\x7f \\xc2\\x9b \\xe2\\x86\\x92 \\x41");
}

TEST(Logger, PrintableAsciiIsWrittenAsItIs) {
  LogCapture capture;
  const std::string plain = "pointer.force_scale: 1.0 -> 0.5 (from /curtain/set 127.0.0.1:9000) [a, b] ~{}|";
  capture.log().info(plain);
  const std::string text = capture.text();
  EXPECT_EQ(message_of(text), plain + "\n");
  EXPECT_NE(text.find(" info  curtain: "), std::string::npos) << text;
}

TEST(Logger, MessagesBelowTheLevelAreNotWritten) {
  LogCapture capture;
  capture.log().set_level(util::LogLevel::warn);
  capture.log().info("quiet");
  capture.log().error("loud");
  EXPECT_EQ(capture.text().find("quiet"), std::string::npos);
  EXPECT_NE(capture.text().find(" error curtain: loud\n"), std::string::npos) << capture.text();
}

// Under systemd with stderr on the journal, each line starts with its syslog priority,
// for `journalctl -p`, and has no timestamp of its own (the journal stamps it).
TEST(Logger, JournalLinesCarryTheirPriorityAndNoTimestamp) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* file = open_memstream(&buffer, &size);
  {
    util::Logger log(util::LogLevel::debug, file, util::LogFormat::journal);
    log.debug("d");
    log.info("i");
    log.warn("w\nx");
    log.error("e");
  }
  std::fflush(file);
  const std::string text(buffer, size);
  std::fclose(file);
  std::free(buffer);
  EXPECT_EQ(text, "<7>debug d\n<6>info i\n<4>warn w\\nx\n<3>error e\n");
}

// The journal format only when stderr is the very stream JOURNAL_STREAM names: a child
// whose stderr was redirected to a file inherits the variable, not the journal.
TEST(Logger, TheJournalFormatOnlyForTheStreamJournalStreamNames) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  struct stat st {};
  ASSERT_EQ(::fstat(fileno(file), &st), 0);
  const std::string mine = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  ::setenv("JOURNAL_STREAM", mine.c_str(), 1);
  EXPECT_EQ(util::log_format_for(file), util::LogFormat::journal);
  ::setenv("JOURNAL_STREAM", (std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino + 1)).c_str(), 1);
  EXPECT_EQ(util::log_format_for(file), util::LogFormat::timestamped);
  ::setenv("JOURNAL_STREAM", "garbage", 1);
  EXPECT_EQ(util::log_format_for(file), util::LogFormat::timestamped);
  ::unsetenv("JOURNAL_STREAM");
  EXPECT_EQ(util::log_format_for(file), util::LogFormat::timestamped);
  std::fclose(file);
}

}  // namespace
}  // namespace curtain::app
