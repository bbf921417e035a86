// The systemd units the package installs (packaging/), as systemd itself reads them
// (systemd-analyze verify), with /usr/bin/curtain pointed at this build, and the config
// they start with (the package's /etc/curtain/curtain.toml). The installed units are
// verified where they are installed by the package's test (package_test.cpp).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <fstream>
#include <regex>

#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

const std::string kPackaging = std::string(CURTAIN_SOURCE_DIR) + "/packaging";

// The unit with /usr/bin/curtain meaning this build.
std::string localised(const std::string& unit_text) {
  return std::regex_replace(unit_text, std::regex("/usr/bin/curtain"), curtain_bin());
}

std::string write_unit(const std::string& name, const std::string& text) {
  const std::string dir = temp_dir("units");
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// systemd-analyze verify; a user unit needs a runtime directory for the user manager.
// --man=no: the man page of Documentation= exists once the package is installed (its
// test verifies the installed units with it).
ProcessResult verify(const std::string& path, bool user) {
  if (!user) return run_process({"systemd-analyze", "verify", "--man=no", path});
  const std::string runtime = temp_dir("units-runtime");
  chmod(runtime.c_str(), 0700);
  return run_process({"env", "XDG_RUNTIME_DIR=" + runtime, "systemd-analyze", "--user", "verify", "--man=no", path});
}

// The config the unit starts: /etc/curtain/curtain.toml, or the user's copy of it.
std::string config_of(const std::string& unit_text) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(unit_text, m, std::regex("--config (\\S+)"))) << unit_text;
  const std::string path = m.size() > 1 ? m[1].str() : "";
  EXPECT_TRUE(path == "/etc/curtain/curtain.toml" || path == "%E/curtain/curtain.toml") << path;
  return kPackaging + "/curtain.toml";
}

struct Unit {
  const char* file;
  bool user;
};
// Its file in ctest's name (not its bytes, which hold a pointer).
void PrintTo(const Unit& u, std::ostream* os) { *os << u.file; }

class Units : public ::testing::TestWithParam<Unit> {};

TEST_P(Units, SystemdAcceptsItAndItStartsAGalleryConfigThatNeedsTheWindow) {
  const Unit u = GetParam();
  const std::string text = localised(read_file(kPackaging + "/" + u.file));
  ASSERT_FALSE(text.empty());
  const std::string path = write_unit(u.file, text);
  const ProcessResult r = verify(path, u.user);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "") << "systemd-analyze had something to say";
  EXPECT_NE(text.find("Restart=always"), std::string::npos);
  EXPECT_NE(text.find("StartLimitIntervalSec=0"), std::string::npos) << "it must never give up restarting";
  EXPECT_NE(text.find("KillSignal=SIGTERM"), std::string::npos);
  EXPECT_NE(text.find("Type=notify"), std::string::npos) << "readiness and the watchdog need Type=notify";
  EXPECT_NE(text.find("WatchdogSec="), std::string::npos) << "a hung main loop must be restarted";
  const std::string config = config_of(text);
  const ProcessResult check = run_process({curtain_bin(), "check-config", config});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(read_file(config).find("window = \"required\""), std::string::npos)
      << config << " must wait for the display, not run headless for ever";
  EXPECT_NE(read_file(config).find("tuned_path = \"/var/lib/curtain/tuned.toml\""), std::string::npos)
      << "`s` must save where the service may write, never into /etc";
}

INSTANTIATE_TEST_SUITE_P(Tools, Units,
                         ::testing::Values(Unit{"curtain.service", false}, Unit{"curtain-kiosk.service", true}),
                         [](const auto& unit) { return std::string(unit.param.user ? "UserKiosk" : "System"); });

// The check is real: systemd-analyze refuses a unit whose program does not exist.
TEST(UnitVerify, AUnitWithAMissingProgramIsRefused) {
  const std::string path =
      write_unit("broken.service", "[Unit]\nDescription=broken\n[Service]\nExecStart=/nonexistent/curtain run\n");
  EXPECT_NE(verify(path, false).exit_code, 0);
}

}  // namespace
}  // namespace curtain::testing
