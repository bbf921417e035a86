// ClothImages: the images at start (taken as the config's check decoded them, not read
// again), and after a reload or setting on the loader thread: the old image stays until
// the new one is ready, an unchanged file costs a stat, and a bad one is told once; the
// loader itself brings each job back, a newer one replacing only its own slot's.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "curtain/render/cloth_images.hpp"
#include "image_loader.hpp"
#include "tests/support/image_files.hpp"
#include "tests/support/process.hpp"

namespace curtain::render {
namespace {

using testing::Bytes;

Bytes png_of(int w, int h, int shade) {
  return testing::png_file({w, h, 2, 8, false}, [=](int x, int, int c) { return c == 0 ? shade : x % 256; });
}

std::string file(const std::string& name, const Bytes& bytes) {
  const std::string path = testing::unique_path("cloth_images", name);
  EXPECT_TRUE(testing::write_bytes(path, bytes));
  return path;
}

RenderDef with_backdrop(const std::string& path) {
  RenderDef def;
  def.backdrop = path;
  return def;
}

// Collects until nothing is loading (at most 10 s): whether an image changed.
bool settle(ClothImages& images, std::vector<std::string>& problems) {
  bool changed = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < give_up) {
    changed = images.collect(problems) || changed;
    if (!images.loading()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_FALSE(images.loading()) << "the loader never finished";
  return changed;
}

TEST(ClothImages, AtStartAnImageTheConfigDecodedIsNotReadAgain) {
  const std::string path = file("ready.png", png_of(32, 16, 10));
  DecodedImage ready;
  std::string error;
  ASSERT_TRUE(load_image(path, {}, ready, error)) << error;
  ClothImages images;
  ASSERT_TRUE(images.load(with_backdrop(path), {}, error, {&ready, 1})) << error;
  EXPECT_EQ(images.backdrop.image(), ready.image.get()) << "the same pixels, shared";
  // Once the file changed, the decoded image is stale: it is read.
  ASSERT_TRUE(testing::write_bytes(path, png_of(40, 16, 20)));
  ClothImages later;
  ASSERT_TRUE(later.load(with_backdrop(path), {}, error, {&ready, 1})) << error;
  ASSERT_NE(later.backdrop.image(), nullptr);
  EXPECT_EQ(later.backdrop.image()->width, 40);
}

TEST(ClothImages, AChangedFileIsReadOnTheLoaderWhileTheOldImageStays) {
  const std::string a = file("a.png", png_of(32, 16, 10)), b = file("b.png", png_of(48, 16, 20));
  ClothImages images;
  std::string error;
  ASSERT_TRUE(images.load(with_backdrop(a), {}, error)) << error;
  const std::uint64_t generation = images.backdrop.generation();
  images.request(with_backdrop(b), {});
  EXPECT_EQ(images.backdrop.image()->width, 32) << "the old image until the new one is ready";
  std::vector<std::string> problems;
  EXPECT_TRUE(settle(images, problems));
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(images.backdrop.image()->width, 48);
  EXPECT_EQ(images.backdrop.generation(), generation + 1);
  EXPECT_FALSE(images.collect(problems)) << "told once";
}

TEST(ClothImages, AnUnchangedFileCostsNoRead) {
  const std::string a = file("same.png", png_of(32, 16, 10));
  ClothImages images;
  std::string error;
  ASSERT_TRUE(images.load(with_backdrop(a), {}, error)) << error;
  std::vector<std::string> problems;
  for (int i = 0; i < 20; ++i) {
    images.request(with_backdrop(a), {});  // what every /curtain/set of another key does
    EXPECT_FALSE(images.loading());
    EXPECT_FALSE(images.collect(problems));
  }
  EXPECT_TRUE(problems.empty());
}

TEST(ClothImages, ABadImageIsToldOnceWithItsReasonAndTheLastGoodOneStays) {
  const Bytes good = png_of(32, 16, 10);
  const std::string a = file("good.png", good), bad = file("bad.png", testing::cut(good, good.size() - 12));
  ClothImages images;
  std::string error;
  ASSERT_TRUE(images.load(with_backdrop(a), {}, error)) << error;
  std::vector<std::string> problems;
  images.request(with_backdrop(bad), {});
  EXPECT_FALSE(settle(images, problems));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "render.backdrop: cannot read image " + bad + ": truncated: it ends without its IEND chunk");
  EXPECT_EQ(images.problem(), problems[0]);
  EXPECT_EQ(images.backdrop.image()->width, 32);
  // The same bad file asked for again (another key set): neither read nor told again.
  for (int i = 0; i < 5; ++i) {
    images.request(with_backdrop(bad), {});
    EXPECT_FALSE(images.loading());
  }
  problems.clear();
  images.collect(problems);
  EXPECT_TRUE(problems.empty());
  // Mended, it is read.
  ASSERT_TRUE(testing::write_bytes(bad, png_of(64, 16, 30)));
  images.request(with_backdrop(bad), {});
  EXPECT_TRUE(settle(images, problems));
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(images.backdrop.image()->width, 64);
  EXPECT_EQ(images.problem(), "");
}

TEST(ClothImages, ALaterRequestWinsOverOneUnderWay) {
  const std::string b = file("b.png", png_of(1024, 1024, 1)), c = file("c.png", png_of(24, 8, 2));
  ClothImages images;
  images.request(with_backdrop(b), {});
  images.request(with_backdrop(c), {});
  std::vector<std::string> problems;
  settle(images, problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_NE(images.backdrop.image(), nullptr);
  EXPECT_EQ(images.backdrop.image()->width, 24);
}

TEST(ClothImages, AMissingFileIsToldAtOnceAndNoPathClearsAtOnce) {
  const std::string a = file("a.png", png_of(32, 16, 10));
  ClothImages images;
  std::string error;
  ASSERT_TRUE(images.load(with_backdrop(a), {}, error)) << error;
  images.request(with_backdrop("/nonexistent/b.png"), {});
  EXPECT_FALSE(images.loading());
  std::vector<std::string> problems;
  images.collect(problems);
  EXPECT_EQ(problems, std::vector<std::string>{"render.backdrop: cannot read image /nonexistent/b.png: no such file"});
  EXPECT_EQ(images.backdrop.image()->width, 32);
  images.request(with_backdrop(""), {});
  EXPECT_EQ(images.backdrop.image(), nullptr);
  EXPECT_TRUE(images.collect(problems));
  EXPECT_EQ(images.problem(), "");
}

// load() at start: each slot's own key in its reason, the texture's first when both fail
// (and problem() the same), the backdrop's when only it does; a decoded image is taken
// only for its own path and the file's current identity.
TEST(ClothImages, AtStartEachSlotsReasonNamesItsKeyTheTexturesFirst) {
  RenderDef both;
  both.style = "textured";
  both.texture = "/nonexistent/t.png";
  both.backdrop = "/nonexistent/b.png";
  ClothImages images;
  std::string error;
  EXPECT_FALSE(images.load(both, {}, error));
  EXPECT_EQ(error, "render.texture: cannot read image /nonexistent/t.png: no such file");
  EXPECT_EQ(images.problem(), "render.texture: cannot read image /nonexistent/t.png: no such file");
  EXPECT_EQ(images.backdrop.problem(), "render.backdrop: cannot read image /nonexistent/b.png: no such file");
  const std::string good = file("good.png", png_of(8, 4, 30));
  RenderDef backdrop_bad = both;
  backdrop_bad.texture = good;
  ClothImages second;
  error.clear();
  EXPECT_FALSE(second.load(backdrop_bad, {}, error));
  EXPECT_EQ(error, "render.backdrop: cannot read image /nonexistent/b.png: no such file");
  EXPECT_EQ(second.problem(), error);
  ASSERT_NE(second.texture.image(), nullptr);

  // Decoded for another path, or before the file was rewritten: read again.
  const std::string other = file("other.png", png_of(2, 2, 0));
  DecodedImage decoded;
  ASSERT_TRUE(load_image(other, {}, decoded, error)) << error;
  DecodedImage elsewhere = decoded;
  elsewhere.path = good;
  ClothImages third;
  ASSERT_TRUE(third.load(with_backdrop(good), {}, error, std::span(&decoded, 1))) << error;
  EXPECT_EQ(third.backdrop.image()->width, 8) << "another path's image";
  ClothImages fourth;
  ASSERT_TRUE(fourth.load(with_backdrop(good), {}, error, std::span(&elsewhere, 1))) << error;
  EXPECT_EQ(fourth.backdrop.image()->width, 8) << "an image of another identity";
  DecodedImage current;
  ASSERT_TRUE(load_image(good, {}, current, error)) << error;
  current.image = std::make_shared<RgbImage>(RgbImage{3, 1, std::vector<std::uint8_t>(9, 0)});
  ClothImages fifth;
  ASSERT_TRUE(fifth.load(with_backdrop(good), {}, error, std::span(&current, 1))) << error;
  EXPECT_EQ(fifth.backdrop.image()->width, 3) << "its own path and identity: taken as it is";
  DecodedImage renamed = current;
  renamed.path = other;
  ClothImages sixth;
  ASSERT_TRUE(sixth.load(with_backdrop(good), {}, error, std::span(&renamed, 1))) << error;
  EXPECT_EQ(sixth.backdrop.image()->width, 8) << "the file's identity under another path";
}

TEST(ClothImages, TheTextureIsReadOnlyForTheTexturedStyle) {
  RenderDef def;
  def.texture = file("t.png", png_of(16, 16, 5));
  ClothImages images;
  std::string error;
  ASSERT_TRUE(images.load(def, {}, error)) << error;
  EXPECT_EQ(images.texture.image(), nullptr);
  def.style = "textured";
  images.request(def, {});
  std::vector<std::string> problems;
  EXPECT_TRUE(settle(images, problems));
  ASSERT_NE(images.texture.image(), nullptr);
  EXPECT_EQ(images.texture.image()->width, 16);
}

// Takes what the loader finishes until it is idle (at most 10 s), in the order it finished.
std::vector<ImageLoader::Done> drain(ImageLoader& loader) {
  std::vector<ImageLoader::Done> all;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < give_up) {
    for (ImageLoader::Done& d : loader.take()) all.push_back(std::move(d));
    if (loader.idle()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(loader.idle()) << "the loader never finished";
  return all;
}

// Each job comes back with its slot and ticket, decoded or with its reason; a newer job
// for a slot replaces that slot's job not yet started, never another slot's.
TEST(ImageLoader, EachJobComesBackAndALaterOneReplacesOnlyItsOwnSlots) {
  // A big image first keeps the loader decoding while the others are queued behind it.
  const std::string big = file("loader_big.png", png_of(1000, 1000, 5));
  const std::string a = file("loader_a.png", png_of(32, 16, 10));
  const std::string b = file("loader_b.png", png_of(8, 4, 20));
  ImageLoader loader;
  EXPECT_TRUE(loader.idle());
  loader.post({0, 6, big, {}});
  EXPECT_FALSE(loader.idle()) << "queued, under way or done: not idle";
  loader.post({1, 7, a, {}});
  loader.post({0, 8, "/nonexistent/x.png", {}});
  loader.post({0, 9, b, {}});
  const std::vector<ImageLoader::Done> done = drain(loader);
  int slot1 = 0;
  for (const ImageLoader::Done& d : done) {
    if (d.slot == 1) {
      ++slot1;
      EXPECT_EQ(d.ticket, 7u);
      EXPECT_TRUE(d.ok) << d.error;
      ASSERT_NE(d.image.image, nullptr);
      EXPECT_EQ(d.image.image->width, 32);
      EXPECT_EQ(d.image.path, a);
    } else if (d.ticket == 6) {  // only if it had started before the newer jobs came
      EXPECT_TRUE(d.ok) << d.error;
    } else if (d.ticket == 8) {
      EXPECT_FALSE(d.ok);
      EXPECT_EQ(d.image.image, nullptr);
      EXPECT_EQ(d.error, "cannot read image /nonexistent/x.png: no such file");
    }
  }
  EXPECT_EQ(slot1, 1);
  ASSERT_FALSE(done.empty());
  EXPECT_EQ(done.back().slot == 0 ? done.back().ticket : 0u, 9u) << "slot 0's last job finishes last";
  const auto last0 = std::find_if(done.rbegin(), done.rend(), [](const ImageLoader::Done& d) { return d.slot == 0; });
  ASSERT_NE(last0, done.rend());
  EXPECT_EQ(last0->ticket, 9u);
  EXPECT_TRUE(last0->ok) << last0->error;
  ASSERT_NE(last0->image.image, nullptr);
  EXPECT_EQ(last0->image.image->width, 8);
  EXPECT_TRUE(loader.take().empty());
}

}  // namespace
}  // namespace curtain::render
