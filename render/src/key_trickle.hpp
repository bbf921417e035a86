// Key presses and releases, at most one of each key a frame, for Dear ImGui 1.86 (Debian
// 12's): its SDL backend reads a key as held or not when a frame starts, so a key pressed
// and released between two frames (a quick Enter on a frame the machine made slow) was
// never seen, and a typed value waited for ever. ImGui 1.87 and later queue key events
// and hand them out over frames themselves; this does the same in front of 1.86.
#pragma once

#include <SDL.h>

#include <vector>

namespace curtain::render {

class KeyTrickle {
 public:
  // This frame's events, in order: the ones held from the last frame, then `polled`. A
  // release of a key pressed earlier in the same frame, and every keyboard event after
  // it, are held for the next frame; the other events pass at once. The events returned
  // are valid until the next call (the buffers are kept, so a frame allocates nothing
  // once they have grown).
  const std::vector<SDL_Event>& frame(const std::vector<SDL_Event>& polled);

  // Events waiting for a later frame.
  std::size_t held() const { return held_.size(); }

  // More held than this (a flood of key events) and they all pass: a key is then late,
  // not lost, and never held for more frames than a person types keys.
  static constexpr std::size_t kMaxHeld = 256;

 private:
  std::vector<SDL_Event> held_;
  std::vector<SDL_Event> batch_, now_;
  std::vector<SDL_Scancode> pressed_;
};

}  // namespace curtain::render
