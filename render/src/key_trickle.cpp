#include "key_trickle.hpp"

#include <algorithm>

namespace curtain::render {

namespace {

bool is_keyboard(const SDL_Event& e) {
  return e.type == SDL_KEYDOWN || e.type == SDL_KEYUP || e.type == SDL_TEXTINPUT || e.type == SDL_TEXTEDITING;
}

}  // namespace

const std::vector<SDL_Event>& KeyTrickle::frame(const std::vector<SDL_Event>& polled) {
  batch_.clear();
  batch_.swap(held_);  // held_ is empty now, with batch_'s room
  batch_.insert(batch_.end(), polled.begin(), polled.end());
  now_.clear();
  if (batch_.size() > kMaxHeld) {
    now_.swap(batch_);
    return now_;
  }
  pressed_.clear();
  bool holding = false;
  for (const SDL_Event& e : batch_) {
    if (is_keyboard(e) && !holding && e.type == SDL_KEYUP &&
        std::find(pressed_.begin(), pressed_.end(), e.key.keysym.scancode) != pressed_.end()) {
      holding = true;
    }
    if (is_keyboard(e) && holding) {
      held_.push_back(e);
      continue;
    }
    if (e.type == SDL_KEYDOWN) pressed_.push_back(e.key.keysym.scancode);
    now_.push_back(e);
  }
  return now_;
}

}  // namespace curtain::render
