// Decodes image files on a thread of its own, so the frame loop that asks for one never
// waits for it: the cloth keeps its last image until the new one is ready.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "curtain/render/image_file.hpp"

namespace curtain::render {

class ImageLoader {
 public:
  struct Job {
    int slot = 0;  // whose image: a newer job for the same slot replaces one not yet started
    std::uint64_t ticket = 0;
    std::string path;
    ImageLimits limits;
  };
  struct Done {
    int slot = 0;
    std::uint64_t ticket = 0;
    bool ok = false;
    DecodedImage image;  // when ok
    std::string error;   // when not: "cannot read image F: ..."
  };

  ImageLoader();
  // Waits for the decode under way (bounded by the limits it was given), drops the rest.
  ~ImageLoader();
  ImageLoader(const ImageLoader&) = delete;
  ImageLoader& operator=(const ImageLoader&) = delete;

  void post(Job job);
  // What finished since the last call, in the order it finished.
  std::vector<Done> take();
  // Nothing queued, under way, or finished and not yet taken.
  bool idle() const;

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  std::vector<Done> done_;
  bool busy_ = false;
  bool stopping_ = false;
  std::thread thread_;  // last: starts once the rest exists
};

}  // namespace curtain::render
