// The images a RenderDef names (render.texture, render.backdrop). Read at start (or taken
// from the config's check, which decoded them already) and, when a reload or setting
// names another file or the file itself changed, read again on a loader thread while the
// cloth keeps its last good image. Shared by the window and the headless picture.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "curtain/render/image_file.hpp"
#include "curtain/render/render_def.hpp"

namespace curtain::render {

class ImageLoader;

// One key's image.
class ImageSlot {
 public:
  explicit ImageSlot(std::string key) : key_(std::move(key)) {}

  // The image, or nullptr when there is none.
  const RgbImage* image() const { return shown_.image.get(); }
  // Goes up by one whenever image() changes, so a GL texture knows to upload again.
  std::uint64_t generation() const { return generation_; }
  // Why the file the last request named could not be read ("render.texture: cannot read
  // image F: ..."), "" when it is shown or still loading.
  const std::string& problem() const { return problem_; }

 private:
  friend class ClothImages;
  // A file asked for: the path, what stat said of it then, and the limits it was asked with.
  struct Wanted {
    std::string path;
    std::optional<FileIdentity> identity;
    ImageLimits limits;
    bool operator==(const Wanted&) const = default;
  };
  bool shows(const Wanted& w) const;
  void show(DecodedImage image);
  void clear();

  std::string key_;
  DecodedImage shown_;
  std::optional<Wanted> loading_;  // asked of the loader, not back yet
  std::uint64_t ticket_ = 0;       // the loading_ job's
  std::optional<Wanted> failed_;   // not asked again, nor reported, until the file changes
  std::string problem_;
  std::uint64_t generation_ = 0;
};

class ClothImages {
 public:
  ClothImages();
  ~ClothImages();  // waits for a decode under way
  ClothImages(const ClothImages&) = delete;
  ClothImages& operator=(const ClothImages&) = delete;

  // Makes both slots hold what `def` names now (the texture only for the "textured"
  // style), reading only what changed; an image in `ready` (decoded by the config's check
  // at start) that is the same file is used instead of reading it again. False with the
  // first error; a slot that failed keeps its last good image.
  bool load(const RenderDef& def, const ImageLimits& limits, std::string& error,
            std::span<const DecodedImage> ready = {});
  // The same without waiting: a file that changed is handed to the loader thread and the
  // slots keep their images until collect() takes the new ones. Costs a stat per image.
  void request(const RenderDef& def, const ImageLimits& limits);
  // Takes what the loader finished: true when an image changed since load() or the last
  // collect() (a request for no image clears its slot at once). Appends each problem once.
  bool collect(std::vector<std::string>& problems);
  // A requested image is still being read.
  bool loading() const;
  // The first slot's problem(), "" when both are fine.
  std::string problem() const;

  ImageSlot texture{"render.texture"};
  ImageSlot backdrop{"render.backdrop"};

 private:
  std::vector<ImageSlot*> slots() { return {&texture, &backdrop}; }
  bool load_slot(ImageSlot& slot, const std::string& path, const ImageLimits& limits, std::string& error,
                 std::span<const DecodedImage> ready);
  void request_slot(int index, ImageSlot& slot, const std::string& path, const ImageLimits& limits);
  void fail(ImageSlot& slot, const ImageSlot::Wanted& wanted, const std::string& error, bool report);

  std::unique_ptr<ImageLoader> loader_;  // started at the first request that needs it
  std::uint64_t next_ticket_ = 1;
  std::vector<std::string> new_problems_;
  bool changed_ = false;  // an image changed since the last collect()
};

}  // namespace curtain::render
