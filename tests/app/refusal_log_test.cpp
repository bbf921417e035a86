// The log lines of refused messages (RefusalLog): the first of each (sender, address, type
// tags) at once with the form and the counter, then at most one line a minute per sender
// with the count since, and bounded memory whatever a sender varies.
#include <gtest/gtest.h>

#include <string>

#include "curtain/app/refusal_log.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

input::UnrecognisedMessage refusal(std::string_view address, std::string_view tags, std::uint16_t port,
                                   std::int64_t t) {
  input::UnrecognisedMessage m;
  m.dialect = input::Dialect::pointer;
  m.address = address;
  m.tags = tags;
  m.sender = input::Sender{0x7f000001, port, 12345};
  m.form = ",s id, x y [action]; x, y as i, f, d or h; action 0, 1 or 2";
  m.time_ns = t;
  return m;
}

TEST(RefusalLog, TheFirstOfEachFormIsLoggedAtOnceThenOneLineAMinutePerSender) {
  RefusalLog log;
  log.refused(refusal("/curtain/pointer", "sss", 5000, 0));
  std::vector<std::string> lines = log.take(0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("refused /curtain/pointer ,sss from 127.0.0.1:5000: /curtain/pointer takes ,s id, x y "
                           "[action]; x, y as i, f, d or h; action 0, 1 or 2; counted in "
                           "osc.unknown_by_dialect.pointer",
                           0),
            0u)
      << lines[0];
  // The same again, 100 times in 30 s: nothing until the minute is over.
  for (std::int64_t k = 1; k <= 100; ++k) log.refused(refusal("/curtain/pointer", "sss", 5000, k * 300'000'000));
  EXPECT_TRUE(log.take(30 * kSecond).empty());
  EXPECT_TRUE(log.take(59 * kSecond).empty());
  lines = log.take(60 * kSecond);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("refused 100 more message(s) from 127.0.0.1:5000"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("/curtain/pointer ,sss (osc.unknown_by_dialect.pointer)"), std::string::npos) << lines[0];
  // Quiet: nothing more to say.
  EXPECT_TRUE(log.take(200 * kSecond).empty());
  // A new form of the same sender is a first sighting: logged at once.
  log.refused(refusal("/curtain/pointer", "ssi", 5000, 201 * kSecond));
  EXPECT_EQ(log.take(201 * kSecond).size(), 1u);
  // Another sender's first of the same form too.
  log.refused(refusal("/curtain/pointer", "sss", 5001, 202 * kSecond));
  EXPECT_EQ(log.take(202 * kSecond).size(), 1u);
}

TEST(RefusalLog, ASenderVaryingItsAddressesFillsABoundedSetAndIsThenSummedUp) {
  RefusalLog log;
  std::vector<std::string> addresses;
  constexpr std::size_t kSent = RefusalLog::kMaxForms + 500;
  for (std::size_t k = 0; k < kSent; ++k) addresses.push_back("/forged/" + std::to_string(k));
  for (const std::string& a : addresses) log.refused(refusal(a, "f", 6000, kSecond));
  std::vector<std::string> lines = log.take(kSecond);
  ASSERT_EQ(lines.size(), RefusalLog::kMaxForms + 1) << "one line per remembered form, and one saying the set is full";
  EXPECT_NE(lines.back().find("1024 different forms seen"), std::string::npos) << lines.back();
  lines = log.take(kSecond + RefusalLog::kSummaryEveryNs);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("refused 500 more message(s) from 127.0.0.1:6000"), std::string::npos) << lines[0];
}

TEST(RefusalLog, ManySendersShareOneCountPastTheBound) {
  RefusalLog log;
  for (std::size_t k = 0; k < RefusalLog::kMaxSenders + 10; ++k) {
    for (int again = 0; again < 2; ++again) {
      log.refused(refusal("/x", "f", static_cast<std::uint16_t>(1000 + k), kSecond));
    }
  }
  log.take(kSecond);
  const std::vector<std::string> lines = log.take(0, true);
  ASSERT_EQ(lines.size(), RefusalLog::kMaxSenders + 1);
  EXPECT_NE(lines.back().find("refused 10 more message(s) from other senders (more than 256)"), std::string::npos)
      << lines.back();
}

TEST(RefusalLog, AMessageNoDialectHasSaysSo) {
  input::UnrecognisedMessage m;
  m.address = "/nobody";
  m.tags = "i";
  m.sender = input::Sender{0x7f000001, 7000, 12345};
  EXPECT_EQ(RefusalLog::describe(m),
            "refused /nobody ,i from 127.0.0.1:7000: no dialect reads /nobody; counted in osc.unknown");
  m.control = true;
  m.form = "no arguments";
  m.address = "/curtain/reset";
  EXPECT_EQ(RefusalLog::describe(m),
            "refused /curtain/reset ,i from 127.0.0.1:7000: /curtain/reset takes no "
            "arguments; counted in osc.unknown_by_dialect.control");
}

}  // namespace
}  // namespace curtain::app
