#include "image_loader.hpp"

#include <algorithm>

namespace curtain::render {

ImageLoader::ImageLoader() : thread_([this] { run(); }) {}

ImageLoader::~ImageLoader() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_one();
  thread_.join();
}

void ImageLoader::post(Job job) {
  {
    const std::lock_guard lock(mutex_);
    std::erase_if(queue_, [&](const Job& queued) { return queued.slot == job.slot; });
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
}

std::vector<ImageLoader::Done> ImageLoader::take() {
  const std::lock_guard lock(mutex_);
  std::vector<Done> out;
  out.swap(done_);
  return out;
}

bool ImageLoader::idle() const {
  const std::lock_guard lock(mutex_);
  return queue_.empty() && !busy_ && done_.empty();
}

void ImageLoader::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    Done done{job.slot, job.ticket, false, {}, {}};
    done.ok = load_image(job.path, job.limits, done.image, done.error);
    lock.lock();
    busy_ = false;
    done_.push_back(std::move(done));
  }
}

}  // namespace curtain::render
