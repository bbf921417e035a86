#include "curtain/render/cloth_images.hpp"

#include "image_loader.hpp"

namespace curtain::render {
namespace {

// The texture is only read for the style that shows it (the config refuses any other
// value of render.style; style.hpp parses it for the drawing).
std::string texture_path(const RenderDef& def) { return def.style == "textured" ? def.texture : std::string(); }

}  // namespace

// The limits do not count: a shown image was within the limits it was read with, and a
// setting that would put it outside them is refused by the config's header check.
bool ImageSlot::shows(const Wanted& w) const {
  return shown_.image != nullptr && shown_.path == w.path && w.identity && shown_.identity == *w.identity;
}

void ImageSlot::show(DecodedImage image) {
  shown_ = std::move(image);
  ++generation_;
  problem_.clear();
  failed_.reset();
  loading_.reset();
}

void ImageSlot::clear() {
  if (shown_.image != nullptr) ++generation_;
  shown_ = DecodedImage{};
  problem_.clear();
  failed_.reset();
  loading_.reset();
}

ClothImages::ClothImages() = default;
ClothImages::~ClothImages() = default;

bool ClothImages::load(const RenderDef& def, const ImageLimits& limits, std::string& error,
                       std::span<const DecodedImage> ready) {
  bool ok = load_slot(texture, texture_path(def), limits, error, ready);
  std::string backdrop_error;
  if (!load_slot(backdrop, def.backdrop, limits, backdrop_error, ready)) {
    if (ok) error = backdrop_error;
    ok = false;
  }
  changed_ = false;  // the caller has the images now
  return ok;
}

bool ClothImages::load_slot(ImageSlot& slot, const std::string& path, const ImageLimits& limits, std::string& error,
                            std::span<const DecodedImage> ready) {
  slot.loading_.reset();  // what the loader brings back for it is stale now
  if (path.empty()) {
    changed_ = changed_ || slot.image() != nullptr;
    slot.clear();
    return true;
  }
  const ImageSlot::Wanted wanted{path, file_identity(path), limits};
  if (slot.shows(wanted)) {
    slot.problem_.clear();
    return true;
  }
  for (const DecodedImage& r : ready) {
    if (r.image != nullptr && r.path == path && wanted.identity && r.identity == *wanted.identity) {
      slot.show(r);
      changed_ = true;
      return true;
    }
  }
  DecodedImage image;
  std::string problem;
  if (!load_image(path, limits, image, problem)) {
    fail(slot, wanted, problem, false);
    error = slot.problem_;
    return false;
  }
  slot.show(std::move(image));
  changed_ = true;
  return true;
}

void ClothImages::request(const RenderDef& def, const ImageLimits& limits) {
  request_slot(0, texture, texture_path(def), limits);
  request_slot(1, backdrop, def.backdrop, limits);
}

void ClothImages::request_slot(int index, ImageSlot& slot, const std::string& path, const ImageLimits& limits) {
  if (path.empty()) {
    changed_ = changed_ || slot.image() != nullptr;
    slot.clear();
    return;
  }
  const ImageSlot::Wanted wanted{path, file_identity(path), limits};
  if (slot.shows(wanted)) {
    slot.loading_.reset();  // back to the image shown: a load under way for another is stale
    slot.problem_.clear();
    slot.failed_.reset();
    return;
  }
  if (slot.loading_ == wanted || slot.failed_ == wanted) return;  // under way, or reported already
  if (!wanted.identity) {
    // Nothing to stat, so nothing to read: the reason now, from the same check the
    // config runs.
    const std::string problem = image_header_problem(path, limits);
    fail(slot, wanted, problem.empty() ? "cannot read image " + path + ": it went away" : problem, true);
    return;
  }
  if (!loader_) loader_ = std::make_unique<ImageLoader>();
  slot.loading_ = wanted;
  slot.ticket_ = next_ticket_++;
  loader_->post({index, slot.ticket_, path, limits});
}

bool ClothImages::collect(std::vector<std::string>& problems) {
  if (loader_) {
    for (ImageLoader::Done& done : loader_->take()) {
      ImageSlot& slot = *slots()[static_cast<std::size_t>(done.slot)];
      if (!slot.loading_ || slot.ticket_ != done.ticket) continue;  // superseded by a later request
      const ImageSlot::Wanted wanted = *slot.loading_;
      if (done.ok) {
        slot.show(std::move(done.image));
        changed_ = true;
      } else {
        fail(slot, wanted, done.error, true);
      }
    }
  }
  problems.insert(problems.end(), new_problems_.begin(), new_problems_.end());
  new_problems_.clear();
  const bool changed = changed_;
  changed_ = false;
  return changed;
}

bool ClothImages::loading() const { return texture.loading_.has_value() || backdrop.loading_.has_value(); }

std::string ClothImages::problem() const { return !texture.problem().empty() ? texture.problem() : backdrop.problem(); }

void ClothImages::fail(ImageSlot& slot, const ImageSlot::Wanted& wanted, const std::string& error, bool report) {
  slot.loading_.reset();
  slot.failed_ = wanted;
  slot.problem_ = slot.key_ + ": " + error;
  if (report) new_problems_.push_back(slot.problem_);
}

}  // namespace curtain::render
