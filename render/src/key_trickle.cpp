#include "key_trickle.hpp"

#include <algorithm>

namespace curtain::render {

namespace {

bool is_keyboard(const SDL_Event& e) {
  return e.type == SDL_KEYDOWN || e.type == SDL_KEYUP || e.type == SDL_TEXTINPUT || e.type == SDL_TEXTEDITING;
}

}  // namespace

std::vector<SDL_Event> KeyTrickle::frame(const std::vector<SDL_Event>& polled) {
  std::vector<SDL_Event> batch;
  batch.swap(held_);
  batch.insert(batch.end(), polled.begin(), polled.end());
  if (batch.size() > kMaxHeld) return batch;
  std::vector<SDL_Event> now;
  std::vector<SDL_Scancode> pressed;
  bool holding = false;
  for (const SDL_Event& e : batch) {
    if (is_keyboard(e) && !holding && e.type == SDL_KEYUP &&
        std::find(pressed.begin(), pressed.end(), e.key.keysym.scancode) != pressed.end()) {
      holding = true;
    }
    if (is_keyboard(e) && holding) {
      held_.push_back(e);
      continue;
    }
    if (e.type == SDL_KEYDOWN) pressed.push_back(e.key.keysym.scancode);
    now.push_back(e);
  }
  return now;
}

}  // namespace curtain::render
