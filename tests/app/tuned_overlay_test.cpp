// The tuned file (config.tuned_path): loaded on top of the config file and under --set,
// the only file `s` writes when it is named, left out (and told) when it is broken, and
// watched for reloads with the config file, whose disappearance is told once.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "curtain/app/config_watch.hpp"
#include "curtain/app/runtime.hpp"
#include "curtain/config/load.hpp"
#include "tests/support/process.hpp"

namespace curtain::app {
namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A site: an administrator's config (read-only to the service, as /etc/curtain is) that
// names a tuned file in a folder of its own.
struct Site {
  std::string dir, config, tuned;
  explicit Site(const std::string& name) {
    dir = curtain::testing::temp_dir("tuned") + "/" + name;
    std::filesystem::create_directories(dir + "/state");
    config = dir + "/curtain.toml";
    tuned = dir + "/state/tuned.toml";
    std::ofstream(config) << "# the administrator's file\n[pointer]\nforce_scale = 2.0\ntear_radius = 7.0\n"
                             "[config]\ntuned_path = \"state/tuned.toml\"\n";
  }
};

TEST(TunedOverlay, LoadsBetweenTheConfigFileAndTheCommandLine) {
  Site site("order");
  std::ofstream(site.tuned) << "# tuned on site\n[pointer]\nforce_scale = 3.0\ninfluence_radius = 21.0\n";
  const config::LoadResult r = config::load(site.config, {"pointer.influence_radius=22"});
  ASSERT_TRUE(r.ok()) << r.errors.front().str();
  EXPECT_EQ(r.tuned_path, site.tuned) << "a relative tuned_path is taken from the config file's folder";
  EXPECT_TRUE(r.tuned_errors.empty());
  EXPECT_FLOAT_EQ(r.config.sim.pointer.force_scale, 3.0f) << "the tuned file over the config file";
  EXPECT_FLOAT_EQ(r.config.sim.pointer.tear_radius, 7.0f) << "the config file where nothing is tuned";
  EXPECT_FLOAT_EQ(r.config.sim.pointer.influence_radius, 22.0f) << "--set over the tuned file";
  EXPECT_EQ(r.set_at.at("pointer.force_scale"), site.tuned + ":3");
  EXPECT_EQ(r.set_at.at("pointer.tear_radius"), site.config + ":4");
  EXPECT_EQ(r.set_at.at("pointer.influence_radius"), "--set");

  const std::string shown = config::print_effective(r, site.config);
  EXPECT_NE(shown.find("force_scale = 3.0    # " + site.tuned + ":3"), std::string::npos) << shown;
  EXPECT_NE(shown.find("tear_radius = 7.0    # " + site.config + ":4"), std::string::npos) << shown;
  EXPECT_NE(shown.find("iterations = 3    # default"), std::string::npos) << shown;
  // What it prints is a config: loaded (without the tuned file it names, which it holds
  // already), it gives the same values.
  const std::string copy = site.dir + "/effective.toml";
  std::ofstream(copy) << shown;
  const config::LoadResult again = config::load(copy, {"config.tuned_path=\"\""});
  ASSERT_TRUE(again.ok()) << again.errors.front().str();
  EXPECT_FLOAT_EQ(again.config.sim.pointer.force_scale, 3.0f);
  EXPECT_FLOAT_EQ(again.config.sim.pointer.influence_radius, 22.0f);
}

TEST(TunedOverlay, AMissingTunedFileIsNoErrorAndABrokenOneIsLeftOutWithItsPlace) {
  Site site("broken");
  config::LoadResult r = config::load(site.config, {});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.tuned_errors.empty()) << "not there yet: the first `s` makes it";

  std::ofstream(site.tuned) << "[pointer]\nforce_scale = 3.0\ninfluence_radius = 1e9\n";
  r = config::load(site.config, {});
  ASSERT_TRUE(r.ok()) << "the config loads without it";
  ASSERT_EQ(r.tuned_errors.size(), 1u);
  EXPECT_EQ(r.tuned_errors[0].source, site.tuned);
  EXPECT_EQ(r.tuned_errors[0].line, 3);
  EXPECT_FLOAT_EQ(r.config.sim.pointer.force_scale, 2.0f) << "none of it is applied";

  // The tuned file cannot move itself, or a later `s` would write somewhere else.
  std::ofstream(site.tuned, std::ios::trunc) << "[config]\ntuned_path = \"/etc/passwd\"\n";
  r = config::load(site.config, {});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.tuned_errors.size(), 1u);
  EXPECT_NE(r.tuned_errors[0].message.find("not in the tuned file"), std::string::npos) << r.tuned_errors[0].str();
  EXPECT_EQ(r.config.config.tuned_path, site.tuned);

  std::filesystem::remove(site.tuned);
  std::filesystem::create_directory(site.tuned);
  r = config::load(site.config, {});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.tuned_errors.size(), 1u);
  EXPECT_EQ(r.tuned_errors[0].message, "cannot read the tuned file");
}

render::WindowEvent panel(const std::string& key, const std::string& value) {
  render::WindowEvent e;
  e.kind = render::WindowEvent::Kind::set_value;
  e.key = key;
  e.value = value;
  return e;
}

render::WindowEvent save_key() {
  render::WindowEvent e;
  e.kind = render::WindowEvent::Kind::save_config;
  return e;
}

class ScriptedFrontend final : public Frontend {
 public:
  explicit ScriptedFrontend(std::deque<render::WindowEvent>& events) : events_(events) {}
  bool has_window() const override { return true; }
  void poll(std::vector<render::WindowEvent>& out) override {
    out.insert(out.end(), events_.begin(), events_.end());
    events_.clear();
  }
  void draw(const sim::ClothView&, const render::HudInfo&, const render::TuningValues&) override {}
  void apply(const render::RenderDef&) override {}
  std::vector<std::string> take_image_problems() override { return {}; }
  bool paces_frames() const override { return false; }
  bool screenshot(const sim::ClothView&, const std::string&, std::string&) override { return true; }

 private:
  std::deque<render::WindowEvent>& events_;
};

TEST(TunedOverlay, SavingWritesOnlyTheTunedFileAndOnlyWhatChanged) {
  Site site("save");
  const std::string admin = file_text(site.config);
  chmod(site.config.c_str(), 0644);
  std::ofstream(site.tuned) << "# tuned on site: keep this comment\n[pointer]\nforce_scale = 3.0\n";
  config::LoadResult loaded = config::load(site.config, {"osc.ports=[]"});
  ASSERT_TRUE(loaded.ok());
  util::Logger log(util::LogLevel::error);
  std::deque<render::WindowEvent> events;
  std::string saved;
  Runtime rt(loaded.config, log, RuntimeHooks{{}, {}, {}, [&](const std::string& p) { saved = p; }}, site.config);
  rt.attach(std::make_unique<ScriptedFrontend>(events));
  events.push_back(panel("pointer.influence_radius", "20"));
  events.push_back(save_key());
  ASSERT_TRUE(rt.handle_frontend_events(0));
  EXPECT_EQ(saved, site.tuned);
  EXPECT_EQ(file_text(site.config), admin) << "the administrator's file is never written, even when it could be";
  const std::string tuned = file_text(site.tuned);
  EXPECT_NE(tuned.find("# tuned on site: keep this comment"), std::string::npos) << tuned;
  EXPECT_NE(tuned.find("force_scale = 3.0"), std::string::npos) << tuned;
  EXPECT_NE(tuned.find("influence_radius = 20.0"), std::string::npos) << tuned;
  EXPECT_EQ(tuned.find("ports"), std::string::npos) << "a --set stays out: " << tuned;
  EXPECT_EQ(tuned.find("tear_radius"), std::string::npos) << "nothing that did not change: " << tuned;

  // The next start reads it back on top of the administrator's file.
  const config::LoadResult next = config::load(site.config, {});
  ASSERT_TRUE(next.ok());
  EXPECT_FLOAT_EQ(next.config.sim.pointer.influence_radius, 20.0f);
  EXPECT_FLOAT_EQ(next.config.sim.pointer.tear_radius, 7.0f);
}

TEST(TunedOverlay, ASenderCannotMoveWhereSavingWrites) {
  Site site("remote");
  config::LoadResult loaded = config::load(site.config, {});
  ASSERT_TRUE(loaded.ok());
  util::Logger log(util::LogLevel::error);
  Runtime rt(loaded.config, log, RuntimeHooks{}, site.config);
  const std::string error = rt.controller().apply_setting("config.tuned_path", "\"/tmp/elsewhere.toml\"", "test");
  EXPECT_NE(error.find("config file or by --set only"), std::string::npos) << error;
  EXPECT_EQ(rt.config().config.tuned_path, site.tuned);
}

TEST(ConfigWatch, SeesEitherFileChangeAndTellsAVanishedConfigOnce) {
  Site site("watch");
  ConfigWatch watch(site.config, site.tuned);
  EXPECT_FALSE(watch.check().reload);
  std::ofstream(site.tuned) << "[pointer]\nforce_scale = 3.0\n";
  EXPECT_TRUE(watch.check().reload) << "a tuned file that appears";
  EXPECT_FALSE(watch.check().reload);
  std::ofstream(site.tuned, std::ios::app) << "tear_radius = 9.0\n";
  EXPECT_TRUE(watch.check().reload) << "a tuned file that grows";
  watch.written(site.tuned);
  EXPECT_FALSE(watch.check().reload) << "what curtain wrote itself is no edit";

  const std::string kept = site.dir + "/kept.toml";
  std::filesystem::rename(site.config, kept);
  ConfigWatch::Check c = watch.check();
  EXPECT_FALSE(c.reload);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("it is gone; the run keeps the config it has"), std::string::npos) << c.warnings[0];
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(watch.check().warnings.empty()) << "told once";

  std::filesystem::create_directory(site.config);  // something that is not a file in its place
  c = watch.check();
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("no longer a regular file"), std::string::npos) << c.warnings[0];
  EXPECT_FALSE(c.reload);
  std::filesystem::remove(site.config);
  EXPECT_EQ(watch.check().warnings.size(), 1u);

  std::ofstream(kept, std::ios::app) << "# edited while away\n";
  std::filesystem::rename(kept, site.config);
  c = watch.check();
  EXPECT_TRUE(c.reload);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0], "config " + site.config + " is back");
}

}  // namespace
}  // namespace curtain::app
