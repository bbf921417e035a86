// The saver (config::update_toml_text, config::save_keys) on every layout of a table and
// a key that TOML allows, and on the files around it: what it writes parses back (with
// toml++, as curtain reads it) to the new value and every old one, keeps comments and
// layout, or it refuses and the file stays byte for byte.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "curtain/config/save.hpp"
#include "curtain/config/schema.hpp"
#include "tests/support/process.hpp"

namespace curtain::config {
namespace {

using testing::read_file;
using testing::temp_dir;
using testing::unique_path;

const std::string kTransform = "[2.0, 0.0, 10.0, 0.0, 2.0, 20.0, 0.0, 0.0, 1.0]";

// The update, failing the test (with the text) when it was refused.
std::string updated(std::string_view text, const KeyChanges& changes) {
  const TextUpdate u = update_toml_text(text, changes);
  EXPECT_TRUE(u.ok) << u.error << "\n--- text:\n" << text;
  return u.text;
}

toml::table parsed(const std::string& text) {
  try {
    return toml::parse(text);
  } catch (const toml::parse_error& e) {
    ADD_FAILURE() << "not valid TOML: " << e << "\n--- text:\n" << text;
    return {};
  }
}

// The value at a dotted key, as TOML text (toml++'s own printing), or "<missing>".
std::string value_at(const toml::table& t, const std::string& dotted) {
  const toml::node_view<const toml::node> n = t.at_path(dotted);
  if (!n) return "<missing>";
  std::ostringstream s;
  n.visit([&](const auto& v) { s << v; });
  return s.str();
}

std::string value_text(const std::string& toml_value) { return value_at(parsed("v = " + toml_value), "v"); }

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(ConfigSave, AMultiLineArrayIsReplacedWholeAndTheLinesAroundItStay) {
  const std::string text =
      "# site\n[mapping.kinectv2]\ntransform = [1.0, 0.0, 0.0,  # row 1\n"
      "             0.0, 1.0, 0.0,\n             0.0, 0.0, 1.0]  # fitted on site\n"
      "x_min = -1.5  # metres\n";
  const std::string out = updated(text, {{"mapping.kinectv2.transform", kTransform}});
  EXPECT_EQ(out,
            "# site\n[mapping.kinectv2]\ntransform = " + kTransform + "  # fitted on site\nx_min = -1.5  # metres\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(value_at(t, "mapping.kinectv2.transform"), value_text(kTransform));
  EXPECT_EQ(value_at(t, "mapping.kinectv2.x_min"), "-1.5");
}

TEST(ConfigSave, ADottedKeyUnderItsTableIsReplacedAndNewKeysFollowItsSpelling) {
  const std::string text = "[mapping]\nkinectv2.transform = [1, 0, 0, 0, 1, 0, 0, 0, 1]\nkinectv2.x_min = 0.5\n";
  const std::string out = updated(text, {{"mapping.kinectv2.transform", kTransform},
                                         {"mapping.kinectv2.y_min", "0.25"},
                                         {"mapping.tuio.transform", kTransform}});
  EXPECT_EQ(out, "[mapping]\nkinectv2.transform = " + kTransform +
                     "\nkinectv2.x_min = 0.5\nkinectv2.y_min = 0.25\ntuio.transform = " + kTransform + "\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(value_at(t, "mapping.tuio.transform"), value_text(kTransform));
  EXPECT_EQ(value_at(t, "mapping.kinectv2.x_min"), "0.5");
}

TEST(ConfigSave, AnInlineTableTakesItsNewKeysInsideItsBraces) {
  const std::string text = "mapping = { kinectv2 = { transform = [1, 0, 0, 0, 1, 0, 0, 0, 1] } }  # one line\n";
  const std::string out = updated(text, {{"mapping.kinectv2.transform", kTransform},
                                         {"mapping.kinectv2.x_min", "0.5"},
                                         {"mapping.tuio.transform", kTransform}});
  EXPECT_EQ(out, "mapping = { kinectv2 = { transform = " + kTransform +
                     ", x_min = 0.5 }, tuio.transform = " + kTransform + " }  # one line\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(value_at(t, "mapping.kinectv2.x_min"), "0.5");
  EXPECT_EQ(value_at(t, "mapping.tuio.transform"), value_text(kTransform));
}

TEST(ConfigSave, AnInlineTableUnderAHeaderAndAnEmptyOne) {
  const std::string text = "[mapping]\nkinectv2 = { transform = [1, 0, 0, 0, 1, 0, 0, 0, 1] }\ntuio = {}\n";
  const std::string out =
      updated(text, {{"mapping.kinectv2.transform", kTransform}, {"mapping.tuio.transform", kTransform}});
  EXPECT_EQ(out,
            "[mapping]\nkinectv2 = { transform = " + kTransform + " }\ntuio = { transform = " + kTransform + " }\n");
  parsed(out);
}

// The blanks before an inline table's closing brace stay after the new key, spaces and
// tabs alike; an empty table with blanks inside gets no extra one.
TEST(ConfigSave, AnInlineTableKeepsTheBlanksBeforeItsClosingBrace) {
  const std::string text = "[mapping]\nkinectv2 = {\t \t}\ntuio = { x_min = 0.0 \t }\n";
  const std::string out = updated(text, {{"mapping.kinectv2.transform", kTransform}, {"mapping.tuio.x_max", "0.75"}});
  EXPECT_EQ(out,
            "[mapping]\nkinectv2 = { transform = " + kTransform + "\t \t}\ntuio = { x_min = 0.0, x_max = 0.75 \t }\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(value_at(t, "mapping.kinectv2.transform"), value_text(kTransform));
  EXPECT_EQ(value_at(t, "mapping.tuio.x_max"), "0.75");
}

TEST(ConfigSave, QuotedTableNamesAndQuotedKeys) {
  const std::string text =
      "[ mapping . \"kinectv2\" ]\n\"transform\" = [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
      "[mapping.'tuio']\n'x_min' = 0.0\n";
  const std::string out = updated(
      text,
      {{"mapping.kinectv2.transform", kTransform}, {"mapping.kinectv2.x_min", "0.5"}, {"mapping.tuio.x_max", "0.75"}});
  EXPECT_EQ(out, "[ mapping . \"kinectv2\" ]\n\"transform\" = " + kTransform +
                     "\nx_min = 0.5\n[mapping.'tuio']\n'x_min' = 0.0\nx_max = 0.75\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(value_at(t, "mapping.tuio.x_min"), "0.0");
  EXPECT_EQ(value_at(t, "mapping.tuio.x_max"), "0.75");
}

TEST(ConfigSave, ADottedKeyAtTheTopLevelStaysThereAndANewTableGoesAtTheEnd) {
  const std::string text = "mapping.kinectv2.transform = [1, 0, 0, 0, 1, 0, 0, 0, 1]\n\n[cloth]\nrows = 40\n";
  const std::string out = updated(
      text, {{"mapping.kinectv2.transform", kTransform}, {"mapping.tuio.x_min", "0.5"}, {"world.width", "800.0"}});
  EXPECT_EQ(out, "mapping.kinectv2.transform = " + kTransform +
                     "\nmapping.tuio.x_min = 0.5\n\n[cloth]\nrows = 40\n\n[world]\nwidth = 800.0\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(value_at(t, "cloth.rows"), "40");
  EXPECT_EQ(value_at(t, "world.width"), "800.0");
}

TEST(ConfigSave, ATableOnlyImpliedByDeeperHeadersGetsAHeaderOfItsOwn) {
  const std::string text = "[mapping.kinectv2]\nx_min = 0.0\n";
  const std::string out = updated(text, {{"mapping.tuio.x_min", "0.5"}, {"mapping.pointer.x_max", "2.0"}});
  EXPECT_EQ(out, "[mapping.kinectv2]\nx_min = 0.0\n\n[mapping.tuio]\nx_min = 0.5\n\n[mapping.pointer]\nx_max = 2.0\n");
  parsed(out);
}

TEST(ConfigSave, AHeaderWithNoKeysYetTakesTheKeyUnderItNotAtTheEnd) {
  const std::string text = "[cloth]\n\n# the world\n[world]\nwidth = 640.0\n";
  const std::string out = updated(text, {{"cloth.spacing", "6.0"}});
  EXPECT_EQ(out, "[cloth]\nspacing = 6.0\n\n# the world\n[world]\nwidth = 640.0\n");
  const std::string last = updated("[world]\nwidth = 640.0\n[cloth]", {{"cloth.spacing", "6.0"}});
  EXPECT_EQ(last, "[world]\nwidth = 640.0\n[cloth]\nspacing = 6.0\n");
}

TEST(ConfigSave, ArraysOfTablesStayAndAKeyInsideOneIsRefused) {
  const std::string text = "[[custom]]\nname = \"a\"\n[[custom]]\nname = \"b\"\n[mapping.kinectv2]\nx_min = 0.0\n";
  const std::string out = updated(text, {{"mapping.kinectv2.transform", kTransform}});
  EXPECT_EQ(out, "[[custom]]\nname = \"a\"\n[[custom]]\nname = \"b\"\n[mapping.kinectv2]\nx_min = 0.0\ntransform = " +
                     kTransform + "\n");
  EXPECT_EQ(parsed(out).at_path("custom[1].name").value_or(std::string()), "b");
  const TextUpdate through = update_toml_text(text, {{"custom.name", "\"c\""}});
  EXPECT_FALSE(through.ok);
  EXPECT_NE(through.error.find("custom is an array of tables"), std::string::npos) << through.error;
  const TextUpdate as_value = update_toml_text(text, {{"custom", "1"}});
  EXPECT_FALSE(as_value.ok);
  EXPECT_NE(as_value.error.find("custom is an array of tables in the file, not a value"), std::string::npos)
      << as_value.error;
}

// An array is one value when it is written as `key = [...]` (on one line or several, of
// numbers or of inline tables) and tables when it is written as [[key]] headers, whatever
// the columns its lines start at: a value is replaced whole and the table's next key
// follows its last line; each [[key]] table takes its own keys.
TEST(ConfigSave, AnArrayIsAValueWhenWrittenAfterItsKeyAndTablesWhenWrittenAsHeaders) {
  const std::string values = "[a]\n  list = [1,\n2]\nrows = [\n  {x = 1},\n  {x = 2},\n]\n[b]\nk = 1\n";
  EXPECT_EQ(updated(values, {{"a.list", "[3]"}, {"a.rows", "[]"}, {"a.new", "4"}}),
            "[a]\n  list = [3]\nrows = []\nnew = 4\n[b]\nk = 1\n");
  // render.output written as a value holds no tables to index, even of inline tables.
  const TextUpdate into_value =
      update_toml_text("[render]\noutput = [\n  {display = 0},\n]\n", {{"render.output.0.display", "1"}});
  EXPECT_FALSE(into_value.ok);
  EXPECT_NE(into_value.error.find("render.output is a value in the file, not a table"), std::string::npos)
      << into_value.error;

  const std::string tables =
      "[render]\nhud = true\n    [[render.output]]\n    display = 0\n[[render.output]]\ndisplay = 1\n";
  EXPECT_EQ(updated(tables, {{"render.output.1.display", "2"}, {"render.output.0.gain", "0.5"}, {"render.new", "8"}}),
            "[render]\nhud = true\nnew = 8\n    [[render.output]]\n    display = 0\n    gain = 0.5\n[[render.output]]\n"
            "display = 2\n");
  const TextUpdate as_value = update_toml_text(tables, {{"render.output", "[]"}});
  EXPECT_FALSE(as_value.ok);
  EXPECT_NE(as_value.error.find("render.output is an array of tables in the file, not a value"), std::string::npos)
      << as_value.error;
}

TEST(ConfigSave, HashesAndEscapedQuotesInStringsAreNotCommentsAndTrailingCommentsStay) {
  const std::string text =
      "[custom.hands]\naddress = \"/hands/#/\\\"right\\\"\"  # the \"address\" = 1 # still comment\n"
      "note = 'a # b' # literal\ntexture = \"C:\\\\images\\\\a.png\"   # backslashes\n";
  const std::string out =
      updated(text, {{"custom.hands.address", "\"/h/#/\\\"l\\\"\""}, {"custom.hands.texture", "\"D:\\\\x\\\\\""}});
  EXPECT_EQ(out,
            "[custom.hands]\naddress = \"/h/#/\\\"l\\\"\"  # the \"address\" = 1 # still comment\n"
            "note = 'a # b' # literal\ntexture = \"D:\\\\x\\\\\"   # backslashes\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(t.at_path("custom.hands.address").value_or(std::string()), "/h/#/\"l\"");
  EXPECT_EQ(t.at_path("custom.hands.texture").value_or(std::string()), "D:\\x\\");
  EXPECT_EQ(t.at_path("custom.hands.note").value_or(std::string()), "a # b");
}

TEST(ConfigSave, AHeaderInsideAMultiLineStringIsNotATable) {
  const std::string text =
      "[render]\nnote = \"\"\"\n[mapping.kinectv2]\nx_min = 1\n\"\"\"\n"
      "lit = '''\n[cloth]'''\n";
  const std::string out = updated(text, {{"mapping.kinectv2.x_min", "0.5"}, {"cloth.rows", "30"}});
  EXPECT_EQ(out, text + "\n[mapping.kinectv2]\nx_min = 0.5\n\n[cloth]\nrows = 30\n");
  const toml::table t = parsed(out);
  EXPECT_EQ(t.at_path("render.note").value_or(std::string()), "[mapping.kinectv2]\nx_min = 1\n");
  // The real, empty [cloth] comes after a string that looks like it.
  const std::string fake = "[render]\nnote = \"\"\"\n[cloth]\n\"\"\"\n[cloth]\n";
  EXPECT_EQ(updated(fake, {{"cloth.rows", "30"}}), fake + "rows = 30\n");
}

TEST(ConfigSave, ACrlfFileGetsCrlfLines) {
  const std::string text = "[cloth]\r\nrows = 40 # rows\r\n[world]\r\nwidth = 640.0\r\n";
  const std::string out =
      updated(text, {{"cloth.rows", "30"}, {"cloth.spacing", "6.0"}, {"render.style", "\"lines\""}});
  EXPECT_EQ(out,
            "[cloth]\r\nrows = 30 # rows\r\nspacing = 6.0\r\n[world]\r\nwidth = 640.0\r\n\r\n[render]\r\n"
            "style = \"lines\"\r\n");
}

TEST(ConfigSave, AFileWithoutATrailingNewlineOrWithAByteOrderMark) {
  EXPECT_EQ(updated("[cloth]\nrows = 40", {{"cloth.spacing", "6.0"}}), "[cloth]\nrows = 40\nspacing = 6.0\n");
  EXPECT_EQ(updated("[cloth]\nrows = 40", {{"world.width", "800.0"}}),
            "[cloth]\nrows = 40\n\n[world]\nwidth = 800.0\n");
  EXPECT_EQ(updated("\xEF\xBB\xBF[cloth]\nrows = 40\n", {{"cloth.rows", "\"é\""}}),
            "\xEF\xBB\xBF[cloth]\nrows = \"é\"\n");
  EXPECT_EQ(updated("", {{"cloth.rows", "30"}}), "[cloth]\nrows = 30\n");
}

TEST(ConfigSave, ValuesAfterMultiByteCharactersAreFoundByTheirCodePointColumns) {
  const std::string text =
      "[render]\n\"clé ☂\" = \"été 𝄞\"   # ☂\nx = [\"☂\", \"𝄞\"]  # 𝄞\n"
      "y = { \"☂\" = \"𝄞\", z = 2 }\n";
  EXPECT_EQ(updated(text, {{"render.x", "2"}, {"render.clé ☂", "\"b\""}, {"render.y.z", "3"}}),
            "[render]\n\"clé ☂\" = \"b\"   # ☂\nx = 2  # 𝄞\ny = { \"☂\" = \"𝄞\", z = 3 }\n");
}

TEST(ConfigSave, RefusesTextThatIsNotTomlAndKeysThatNameATableOrPassAValue) {
  EXPECT_FALSE(update_toml_text("[cloth\nrows = 1\n", {{"cloth.rows", "2"}}).ok);
  EXPECT_FALSE(update_toml_text("[a]\nb = 1\n[a]\n", {{"a.c", "2"}}).ok) << "a table defined twice is not TOML";
  const TextUpdate table = update_toml_text("[mapping.kinectv2]\nx_min = 0.0\n", {{"mapping.kinectv2", "1"}});
  EXPECT_FALSE(table.ok);
  EXPECT_NE(table.error.find("mapping.kinectv2 is a table in the file, not a value"), std::string::npos) << table.error;
  const TextUpdate through = update_toml_text("mapping = 3\n", {{"mapping.kinectv2.x_min", "1"}});
  EXPECT_FALSE(through.ok);
  EXPECT_NE(through.error.find("mapping is a value in the file, not a table"), std::string::npos) << through.error;
  const TextUpdate bad_value = update_toml_text("", {{"cloth.rows", "[1,"}});
  EXPECT_FALSE(bad_value.ok);
  EXPECT_NE(bad_value.error.find("the new value of cloth.rows is not one line of TOML"), std::string::npos);
  EXPECT_FALSE(update_toml_text("", {{"cloth.rows", "1\n[x]"}}).ok);
  EXPECT_FALSE(update_toml_text("", {{"cloth..rows", "1"}}).ok);
}

// A quoted key spelled with \u and \U escapes is the key its code points make, in UTF-8
// of one to four bytes (code points with every payload bit set, so no bit is lost): a
// new key of that dotted table follows its statement.
TEST(ConfigSave, AKeySpelledWithUnicodeEscapesIsTheKeyItsCodePointsMake) {
  const std::pair<std::string, std::string> keys[] = {
      {"caf\\u00e9", "caf\xc3\xa9"},       {"\\u07FF", "\xdf\xbf"},
      {"\\uFFFF", "\xef\xbf\xbf"},         {"\\U0001F600", "\xf0\x9f\x98\x80"},
      {"\\U0003FFFF", "\xf0\xbf\xbf\xbf"}, {"\\U0010FFFF", "\xf4\x8f\xbf\xbf"},
  };
  std::string text = "[t]\n\"\\u0078\".a = 0\n", expected = "[t]\n\"\\u0078\".a = 0\nx.b = 0\n";
  KeyChanges changes = {{"t.x.b", "0"}};
  for (std::size_t k = 0; k < std::size(keys); ++k) {
    const auto& [escaped, utf8] = keys[k];
    text += "\"" + escaped + "\".a = 0\n";
    expected += "\"" + escaped + "\".a = 0\n\"" + utf8 + "\".b = " + std::to_string(k + 1) + "\n";
    changes.emplace_back("t." + utf8 + ".b", std::to_string(k + 1));
  }
  const std::string out = updated(text, changes);
  EXPECT_EQ(out, expected);
  EXPECT_EQ(value_at(parsed(out), "t.\xf4\x8f\xbf\xbf.b"), "6");
}

TEST(ConfigSave, AKeyThatNeedsQuotesIsWrittenQuoted) {
  const std::string out = updated("[custom.hands]\nx_arg = 0\n", {{"custom.hands.my key", "\"a\\\"b\""}});
  EXPECT_EQ(out, "[custom.hands]\nx_arg = 0\n\"my key\" = \"a\\\"b\"\n");
  EXPECT_EQ(parsed(out).at_path("custom.hands")["my key"].value_or(std::string()), "a\"b");
}

TEST(ConfigSave, NotANumberReadsBackAsItself) {
  const std::string out = updated("[a]\nx = nan\ny = 1\n", {{"a.y", "2"}});
  EXPECT_EQ(out, "[a]\nx = nan\ny = 2\n");
}

TEST(ConfigSave, EveryKindOfValueReadsBackAsItselfAroundAChange) {
  const std::string text =
      "# dates, times and numbers in every spelling\n[site]\nopened = 1979-05-27T07:32:00Z\nlocal = "
      "1979-05-27T07:32:00\n"
      "day = 1979-05-27\nat = 07:32:00.5\nhex = 0xDEAD_beef\noct = 0o755\nbin = 0b1101\nbig = 1_000_000\n"
      "inf = -inf\nnan = nan\nexp = 6.626e-34\nyes = true\nnested = [[1, 2], [\"a\"], []]\n"
      "tables = [{ a = 1 }, { b = { c = 2 } }]\n";
  const std::string out = updated(text, {{"site.exp", "1.5"}, {"site.new", "\"n\""}});
  EXPECT_EQ(out,
            "# dates, times and numbers in every spelling\n[site]\nopened = 1979-05-27T07:32:00Z\n"
            "local = 1979-05-27T07:32:00\nday = 1979-05-27\nat = 07:32:00.5\nhex = 0xDEAD_beef\noct = 0o755\n"
            "bin = 0b1101\nbig = 1_000_000\ninf = -inf\nnan = nan\nexp = 1.5\nyes = true\n"
            "nested = [[1, 2], [\"a\"], []]\ntables = [{ a = 1 }, { b = { c = 2 } }]\nnew = \"n\"\n");
}

// What the saver writes for a string setting (format_value) is TOML that reads back as the
// same string, whatever bytes it holds: quotes, backslashes, every control character
// (escaped by name or as \u00XX), DEL, and UTF-8 as it is.
TEST(ConfigSave, AStringSettingReadsBackAsItselfWhateverItHolds) {
  std::string every_control;
  for (int c = 1; c < 0x20; ++c) every_control += static_cast<char>(c);
  for (const std::string& s : {std::string("C:\\venue\\\"night\".png"), std::string("\\\\\"\""), every_control,
                               std::string("a\x7f b"), std::string("clé ☂ 𝄞"), std::string()}) {
    const std::string text = format_value(Value{s});
    EXPECT_EQ(text.find_first_of("\n\r"), std::string::npos) << "one line: " << text;
    const toml::table t = parsed("v = " + text);
    EXPECT_EQ(t["v"].value_or(std::string("<not a string>")), s) << text;
  }
  EXPECT_EQ(format_value(Value{std::string("a\"b\\c\td")}), "\"a\\\"b\\\\c\\td\"");
}

TEST(ConfigSave, ATopLevelKeyGoesAfterTheTopLevelKeysOrBeforeTheFirstTable) {
  EXPECT_EQ(updated("title = \"x\"\n\n[cloth]\nrows = 40\n", {{"version", "2"}}),
            "title = \"x\"\nversion = 2\n\n[cloth]\nrows = 40\n");
  EXPECT_EQ(updated("# about\n[cloth]\nrows = 40\n", {{"version", "2"}}), "# about\nversion = 2\n[cloth]\nrows = 40\n");
  EXPECT_EQ(updated("# only a comment", {{"version", "2"}}), "# only a comment\nversion = 2\n");
}

// `text` at the very end of a readable page whose next page cannot be read, so a read past
// the text's end faults at once instead of reading whatever follows it in memory.
class GuardedText {
 public:
  explicit GuardedText(std::string_view text) : page_(static_cast<std::size_t>(sysconf(_SC_PAGESIZE))) {
    void* pages = mmap(nullptr, 2 * page_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (pages == MAP_FAILED || text.size() > page_) throw std::runtime_error("cannot map the guarded text");
    base_ = static_cast<char*>(pages);
    if (mprotect(base_ + page_, page_, PROT_NONE) != 0) throw std::runtime_error("cannot protect the guard page");
    char* at = base_ + page_ - text.size();
    std::copy(text.begin(), text.end(), at);
    view_ = std::string_view(at, text.size());
  }
  ~GuardedText() { munmap(base_, 2 * page_); }
  GuardedText(const GuardedText&) = delete;
  GuardedText& operator=(const GuardedText&) = delete;
  std::string_view view() const { return view_; }

 private:
  std::size_t page_;
  char* base_ = nullptr;
  std::string_view view_;
};

// The saver reads the caller's text and nothing after it (the fuzz target passes a buffer
// of the input's exact size; a caller may pass a view into a larger string): the limit
// scan and toml++ read the view itself, before the saver edits a copy of its own. The
// texts end in each way a reader stops at: a blank last line or one of spaces, a value, a
// comment, a header, a byte order mark, nothing at all; each change is set, added to a
// table, added in a new table, or commented out.
TEST(ConfigSave, NothingPastTheEndOfTheTextIsRead) {
  const std::vector<std::string> texts = {"",
                                          "\n",
                                          "  ",
                                          "# about\n",
                                          "# about\n  ",
                                          "\xEF\xBB\xBF",
                                          "version = 1",
                                          "version = 1\n",
                                          "version = 1 # one",
                                          "# only a comment",
                                          "[cloth]",
                                          "[cloth]\nrows = 40",
                                          "[cloth]\nrows = 40 # rows\n\n",
                                          "'cloth'.\"rows\" = 40\r\n",
                                          "[mapping.kinectv2]\nx_min = -1.0\nx_max = 1.0\n"};
  const KeyChanges changes[] = {
      {{"version", "2"}}, {{"cloth.rows", "41"}}, {{"cloth.columns", "60"}}, {{"sim.iterations", "8"}}};
  for (const std::string& text : texts) {
    SCOPED_TRACE(text);
    const GuardedText guarded(text);
    for (const KeyChanges& change : changes) {
      const TextUpdate u = update_toml_text(guarded.view(), change);
      EXPECT_EQ(u.ok, update_toml_text(text, change).ok);
      EXPECT_EQ(u.text, update_toml_text(text, change).text);
    }
    TextEdits edits;
    edits.set = {{"mapping.kinectv2.transform", kTransform}};
    edits.note = "fitted";
    edits.note_marker = "fitted";
    edits.comment_out = {"mapping.kinectv2.x_min", "mapping.kinectv2.x_max"};
    edits.comment_out_note = "replaced";
    EXPECT_EQ(edit_toml_text(guarded.view(), edits).text, edit_toml_text(text, edits).text);
  }
  // A view into a larger string ends where the view does.
  const std::string buffer = "# about\n  [cloth]\n";
  EXPECT_EQ(updated(std::string_view(buffer.data(), 10), {{"version", "2"}}), "# about\n  \nversion = 2\n");
}

// ---- Notes and keys commented out (calibrate's transform and the ranges it replaces).

TextEdits calibration_edits(const std::string& note) {
  TextEdits e;
  e.set = {{"mapping.kinectv2.transform", kTransform}};
  e.note = note;
  e.note_marker = "curtain calibrate";
  e.comment_out = {"mapping.kinectv2.x_min", "mapping.kinectv2.x_max", "mapping.kinectv2.y_min",
                   "mapping.kinectv2.y_max", "mapping.kinectv2.mirror"};
  e.comment_out_note = "replaced by transform";
  return e;
}

TEST(ConfigSaveEdits, TheRangesBecomeCommentsAndTheTransformGetsItsNote) {
  const std::string text =
      "# venue\n[mapping.kinectv2]\nx_min = -1.2  # left wall\n  x_max = 1.2\ngate = \"depth\"\n"
      "y_min = 0.9\n[cloth]\nrows = 40\n";
  const TextUpdate u = edit_toml_text(text, calibration_edits("curtain calibrate, 2026-01-01: residual 0.5 px"));
  ASSERT_TRUE(u.ok) << u.error;
  EXPECT_EQ(u.text,
            "# venue\n[mapping.kinectv2]\n# x_min = -1.2  # left wall  # replaced by transform\n"
            "  # x_max = 1.2  # replaced by transform\ngate = \"depth\"\n# y_min = 0.9  # replaced by transform\n"
            "# curtain calibrate, 2026-01-01: residual 0.5 px\ntransform = " +
                kTransform + "\n[cloth]\nrows = 40\n");
  EXPECT_EQ(u.commented_out,
            (std::vector<std::string>{"mapping.kinectv2.x_min", "mapping.kinectv2.x_max", "mapping.kinectv2.y_min"}));
  EXPECT_TRUE(u.left.empty());
  const toml::table t = parsed(u.text);
  EXPECT_EQ(value_at(t, "mapping.kinectv2.x_min"), "<missing>");
  EXPECT_EQ(value_at(t, "mapping.kinectv2.gate"), value_text("\"depth\""));
  EXPECT_EQ(value_at(t, "cloth.rows"), "40");

  // Calibrated again: the note is replaced, not stacked, and nothing more is commented.
  const TextUpdate again = edit_toml_text(u.text, calibration_edits("curtain calibrate, 2026-02-02: residual 0.3 px"));
  ASSERT_TRUE(again.ok) << again.error;
  EXPECT_EQ(again.text.find("2026-01-01"), std::string::npos) << again.text;
  EXPECT_NE(again.text.find("# curtain calibrate, 2026-02-02: residual 0.3 px\ntransform = "), std::string::npos)
      << again.text;
  EXPECT_TRUE(again.commented_out.empty());
  EXPECT_EQ(again.text.size(), u.text.size());
}

TEST(ConfigSaveEdits, ANewFileGetsTheNoteAboveTheKeyInANewTable) {
  const TextUpdate u = edit_toml_text("", calibration_edits("curtain calibrate --dialect kinectv2"));
  ASSERT_TRUE(u.ok) << u.error;
  EXPECT_EQ(u.text, "[mapping.kinectv2]\n# curtain calibrate --dialect kinectv2\ntransform = " + kTransform + "\n");
  EXPECT_TRUE(u.commented_out.empty());
}

TEST(ConfigSaveEdits, KeysInAnInlineTableAreLeftAndSaidSo) {
  const std::string text = "[mapping]\nkinectv2 = { x_min = -1.0, x_max = 1.0 }\n";
  const TextUpdate u = edit_toml_text(text, calibration_edits("curtain calibrate"));
  ASSERT_TRUE(u.ok) << u.error;
  EXPECT_EQ(u.left, (std::vector<std::string>{"mapping.kinectv2.x_min", "mapping.kinectv2.x_max"}));
  EXPECT_EQ(value_at(parsed(u.text), "mapping.kinectv2.x_min"), "-1.0");
  EXPECT_EQ(value_at(parsed(u.text), "mapping.kinectv2.transform"), value_text(kTransform));
}

TEST(ConfigSaveEdits, DottedKeysAndCrlfLinesAndAMultiLineValue) {
  const std::string text = "[mapping]\r\nkinectv2.x_min = -1.0\r\nkinectv2.joints = [\r\n  \"HandRight\",\r\n]\r\n";
  TextEdits e = calibration_edits("curtain calibrate");
  e.comment_out.push_back("mapping.kinectv2.joints");
  const TextUpdate u = edit_toml_text(text, e);
  ASSERT_TRUE(u.ok) << u.error;
  EXPECT_EQ(u.text,
            "[mapping]\r\n# kinectv2.x_min = -1.0  # replaced by transform\r\n# kinectv2.joints = [\r\n  # "
            "\"HandRight\",\r\n# ]  # replaced by transform\r\n# curtain calibrate\r\nkinectv2.transform = " +
                kTransform + "\r\n");
}

// ---- save_keys: the file around the text.

class ConfigSaveFile : public ::testing::Test {
 protected:
  std::string dir_ = unique_path("config-save", "dir");
  void SetUp() override { std::filesystem::create_directories(dir_); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

// config::save_config as the window's `s` calls it: the keys that differ between what the
// run started with (the file and its --set overrides) and what it has now, written into the
// file and nothing else. A string with backslashes and quotes is escaped so it reads back
// as itself, in place and before the line's comment; a key whose table header has no keys
// yet goes under that header; a --set given for one run (world.width here, in both
// configs) stays out of the file; and with nothing changed the file stays byte for byte.
TEST_F(ConfigSaveFile, SaveConfigWritesTheKeysTheRunChangedAndNotItsSetOverrides) {
  const std::string path = dir_ + "/venue.toml";
  const std::string text =
      "# the venue\n[render]\nstyle = \"textured\"  # projected\ntexture = \"a.png\"  # the curtain's face\n\n"
      "[cloth]\n\n[world]\nwidth = 640.0\n";
  write_text(path, text);
  Config started;
  started.render.style = "textured";
  started.render.texture = "a.png";
  started.sim.world.width = 800.0f;  // --set world.width=800
  const SaveResult unchanged = save_config(path, started, started);
  EXPECT_TRUE(unchanged.ok) << unchanged.error;
  EXPECT_EQ(unchanged.changed, 0u);
  EXPECT_EQ(read_file(path), text);

  Config current = started;
  current.render.texture = "C:\\venue\\\"night\" #2.png";
  current.sim.cloth.spacing = 6.5f;
  const std::vector<std::pair<std::string, std::string>> changed = changed_keys(started, current);
  ASSERT_EQ(changed.size(), 2u);
  EXPECT_EQ(changed[0].first, "cloth.spacing");
  EXPECT_EQ(changed[1].first, "render.texture");
  const SaveResult r = save_config(path, started, current);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.path, path);
  EXPECT_EQ(r.changed, 2u);
  const std::string written = read_file(path);
  EXPECT_EQ(written,
            "# the venue\n[render]\nstyle = \"textured\"  # projected\n"
            "texture = \"C:\\\\venue\\\\\\\"night\\\" #2.png\"  # the curtain's face\n\n"
            "[cloth]\nspacing = 6.5\n\n[world]\nwidth = 640.0\n");
  const toml::table t = parsed(written);
  EXPECT_EQ(t.at_path("render.texture").value_or(std::string()), current.render.texture);
  EXPECT_EQ(value_at(t, "cloth.spacing"), "6.5");
  EXPECT_EQ(value_at(t, "world.width"), "640.0") << "the --set stays out of the file";
}

TEST_F(ConfigSaveFile, ARefusedLayoutLeavesTheFileByteForByteAndSaysWhatWasNotSaved) {
  const std::string path = dir_ + "/site.toml";
  const std::string text = "# keep\n[mapping]\nkinectv2 = 5  # not a table\n";
  write_text(path, text);
  const SaveResult r = save_keys(path, {{"mapping.kinectv2.transform", kTransform}});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find(path + " was left as it is, because mapping.kinectv2 is a value in the file"),
            std::string::npos)
      << r.error;
  EXPECT_NE(r.error.find("nothing saved (mapping.kinectv2.transform = " + kTransform + ")"), std::string::npos)
      << r.error;
  EXPECT_EQ(read_file(path), text);
  EXPECT_EQ(names(), std::vector<std::string>{"site.toml"}) << "no copy, no temporary";
}

TEST_F(ConfigSaveFile, APlantedTmpLinkIsNotFollowedAndItsVictimIsUntouched) {
  const std::string path = dir_ + "/site.toml", victim = dir_ + "/victim";
  write_text(path, "[cloth]\nrows = 40\n");
  write_text(victim, "precious\n");
  ASSERT_EQ(symlink(victim.c_str(), (path + ".tmp").c_str()), 0);
  ASSERT_EQ(symlink(victim.c_str(), (path + ".saved.toml.tmp").c_str()), 0);
  const SaveResult r = save_keys(path, {{"cloth.rows", "30"}});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(read_file(path), "[cloth]\nrows = 30\n");
  EXPECT_EQ(read_file(victim), "precious\n");
  struct stat st {};
  ASSERT_EQ(lstat((path + ".tmp").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(names(), (std::vector<std::string>{"site.toml", "site.toml.saved.toml.tmp", "site.toml.tmp", "victim"}));
}

TEST_F(ConfigSaveFile, ASymlinkedConfigChangesItsTargetAndStaysALink) {
  std::filesystem::create_directories(dir_ + "/etc");
  const std::string real = dir_ + "/etc/site.toml", link = dir_ + "/site.toml";
  write_text(real, "[cloth]\nrows = 40  # on site\n");
  chmod(real.c_str(), 0640);
  ASSERT_EQ(symlink("etc/site.toml", link.c_str()), 0);
  const SaveResult r = save_keys(link, {{"cloth.rows", "30"}});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.path, link);
  EXPECT_EQ(read_file(real), "[cloth]\nrows = 30  # on site\n");
  struct stat st {};
  ASSERT_EQ(lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(std::filesystem::read_symlink(link), "etc/site.toml");
  ASSERT_EQ(stat(real.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u) << "the mode stays";
  EXPECT_EQ(names(), (std::vector<std::string>{"etc", "site.toml"}));
}

TEST_F(ConfigSaveFile, AReadOnlyFileIsLeftForACopyAndAMissingOneIsCreated) {
  const std::string path = dir_ + "/site.toml";
  write_text(path, "[cloth]\nrows = 40\n");
  chmod(path.c_str(), 0444);
  const SaveResult r = save_keys(path, {{"cloth.rows", "30"}});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.path, path + ".saved.toml");
  EXPECT_EQ(read_file(path), "[cloth]\nrows = 40\n");
  EXPECT_EQ(read_file(path + ".saved.toml"), "[cloth]\nrows = 30\n");
  const SaveResult fresh = save_keys(dir_ + "/new.toml", {{"cloth.rows", "30"}});
  ASSERT_TRUE(fresh.ok) << fresh.error;
  EXPECT_EQ(read_file(dir_ + "/new.toml"), "[cloth]\nrows = 30\n");
}

TEST_F(ConfigSaveFile, ADirectoryOrADeviceIsNotAConfigFile) {
  const SaveResult dir = save_keys(dir_, {{"cloth.rows", "30"}});
  EXPECT_FALSE(dir.ok);
  EXPECT_NE(dir.error.find("is not a regular file"), std::string::npos) << dir.error;
  const SaveResult null = save_keys("/dev/null", {{"cloth.rows", "30"}});
  EXPECT_FALSE(null.ok);
  struct stat st {};
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

}  // namespace
}  // namespace curtain::config
