// The Debian package as an administrator gets it: CPack's .deb of this build (what
// tools/package makes, without its clean build), checked by lintian, then, as root on a
// machine where curtain is not installed, installed with apt-get, used from PATH, its
// units verified where they landed, and purged with apt-get purge.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

namespace fs = std::filesystem;
using std::chrono::seconds;

bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

// The .deb built from this build tree into a fresh folder, or "" (with the reason failed).
std::string build_deb() {
  const std::string dir = temp_dir("package");
  const ProcessResult r =
      run_process({"cpack", "-G", "DEB", "-B", dir, "--config", std::string(CURTAIN_BINARY_DIR) + "/CPackConfig.cmake"},
                  seconds(180));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string deb = dir + "/curtain_" + CURTAIN_VERSION + "_amd64.deb";
  if (exists(deb)) return deb;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".deb") return entry.path().string();
  }
  ADD_FAILURE() << "no .deb in " << dir << ": " << r.out;
  return "";
}

class Package : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { deb_ = new std::string(build_deb()); }
  static void TearDownTestSuite() { delete deb_; }
  static std::string* deb_;
};
std::string* Package::deb_ = nullptr;

TEST_F(Package, HasWhatAGalleryMachineNeedsAndRealDependencies) {
  ASSERT_FALSE(deb_->empty());
  const ProcessResult contents = run_process({"dpkg-deb", "--contents", *deb_});
  ASSERT_EQ(contents.exit_code, 0) << contents.err;
  for (const char* path : {"./usr/bin/curtain", "./etc/curtain/curtain.toml", "./lib/systemd/system/curtain.service",
                           "./usr/lib/systemd/user/curtain-kiosk.service", "./usr/lib/sysusers.d/curtain.conf",
                           "./usr/share/doc/curtain/copyright", "./usr/share/doc/curtain/installation.md",
                           "./usr/share/doc/curtain/examples/synapse-wall.toml", "./usr/share/man/man1/curtain.1.gz"}) {
    EXPECT_NE(contents.out.find(std::string(path) + "\n"), std::string::npos) << path << " missing:\n" << contents.out;
  }
  const ProcessResult control = run_process({"dpkg-deb", "--field", *deb_, "Depends", "Conffiles"});
  EXPECT_EQ(control.exit_code, 0) << control.err;
  // dpkg-shlibdeps found the libraries the executable links, as Debian packages them.
  for (const char* dependency : {"libsdl2-2.0-0", "libpcap0.8", "libsystemd0", "libstdc++6", "liboscpack1", "libgl1"}) {
    EXPECT_NE(control.out.find(dependency), std::string::npos) << dependency << " not in Depends:\n" << control.out;
  }
  const ProcessResult conffiles =
      run_process({"sh", "-c", "dpkg-deb --ctrl-tarfile \"$1\" | tar -xO ./conffiles", "-", *deb_});
  EXPECT_EQ(conffiles.out, "/etc/curtain/curtain.toml\n") << conffiles.err;
}

TEST_F(Package, LintianIsClean) {
  ASSERT_FALSE(deb_->empty());
  if (!exists("/usr/bin/lintian")) GTEST_SKIP() << "lintian is not installed (tools/setup --test installs it)";
  const ProcessResult r = run_process({"lintian", "--fail-on", "error,warning", *deb_}, seconds(180));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find("E: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("W: "), std::string::npos) << r.out;
}

// Installs into this machine: only as root, and only where curtain is not installed
// already (a gallery machine's own curtain is not the test's to purge).
TEST_F(Package, InstallsRunsFromPathVerifiesAndPurgesClean) {
  ASSERT_FALSE(deb_->empty());
  if (::geteuid() != 0) GTEST_SKIP() << "installing needs root";
  if (run_process({"dpkg-query", "-W", "-f=${Status}", "curtain"}).out.find("installed") != std::string::npos) {
    GTEST_SKIP() << "a curtain package is installed on this machine already";
  }
  // apt as an administrator runs it: the dependencies are resolved from what is
  // installed (the build's own libraries), so nothing is downloaded.
  const ProcessResult install = run_process(
      {"env", "DEBIAN_FRONTEND=noninteractive", "apt-get", "install", "-y", "-q", "--no-install-recommends", *deb_},
      seconds(180));
  ASSERT_EQ(install.exit_code, 0) << install.out << install.err;

  const ProcessResult version = run_process({"env", "PATH=/usr/bin:/bin", "curtain", "--version"});
  EXPECT_EQ(version.exit_code, 0) << version.err;
  EXPECT_NE(version.out.find(CURTAIN_VERSION), std::string::npos) << version.out;
  const ProcessResult user = run_process({"id", "curtain"});
  EXPECT_EQ(user.exit_code, 0) << user.err;
  EXPECT_NE(user.out.find("(video)"), std::string::npos) << user.out;
  struct stat st {};
  ASSERT_EQ(::stat("/var/lib/curtain", &st), 0);
  EXPECT_EQ(run_process({"stat", "-c", "%U:%G %a", "/var/lib/curtain"}).out, "curtain:curtain 750\n");
  const ProcessResult verify = run_process({"systemd-analyze", "verify", "/lib/systemd/system/curtain.service"});
  EXPECT_EQ(verify.exit_code, 0) << verify.out << verify.err;
  EXPECT_EQ(verify.err, "") << "systemd-analyze had something to say";
  const std::string runtime = temp_dir("package-runtime");
  ::chmod(runtime.c_str(), 0700);
  const ProcessResult verify_user = run_process({"env", "XDG_RUNTIME_DIR=" + runtime, "systemd-analyze", "--user",
                                                 "verify", "/usr/lib/systemd/user/curtain-kiosk.service"});
  EXPECT_EQ(verify_user.exit_code, 0) << verify_user.out << verify_user.err;
  const ProcessResult check = run_process({"curtain", "check-config", "/etc/curtain/curtain.toml"});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;

  // A conffile: the administrator's edit survives the package being installed again.
  { std::ofstream("/etc/curtain/curtain.toml", std::ios::app) << "# edited on site\n"; }
  const ProcessResult again = run_process({"env", "DEBIAN_FRONTEND=noninteractive", "apt-get", "install", "-y", "-q",
                                           "--reinstall", "--no-install-recommends", *deb_},
                                          seconds(180));
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_NE(read_file("/etc/curtain/curtain.toml").find("# edited on site\n"), std::string::npos);

  const ProcessResult purge =
      run_process({"env", "DEBIAN_FRONTEND=noninteractive", "apt-get", "purge", "-y", "-q", "curtain"}, seconds(180));
  ASSERT_EQ(purge.exit_code, 0) << purge.out << purge.err;
  for (const char* path :
       {"/usr/bin/curtain", "/etc/curtain", "/var/lib/curtain", "/lib/systemd/system/curtain.service",
        "/usr/share/doc/curtain", "/usr/lib/sysusers.d/curtain.conf"}) {
    EXPECT_FALSE(exists(path)) << path << " left after purge";
  }
  EXPECT_EQ(run_process({"dpkg-query", "-W", "curtain"}).exit_code, 1) << "dpkg still knows the package";
}

}  // namespace
}  // namespace curtain::testing
