#include "platform.hpp"

#include <poll.h>
#include <algorithm>
#include <cstdlib>
#include <cstring>

// Last: with the x11 driver it brings in Xlib, whose macros (None, Bool, Status) nothing
// above should see.
#include <SDL_syswm.h>

namespace curtain::render {
namespace {

constexpr std::uint32_t kTearButtons = SDL_BUTTON_RMASK | SDL_BUTTON_MMASK;
constexpr std::uint32_t kCurtainButtons = SDL_BUTTON_LMASK | kTearButtons;

// SDL_VIDEODRIVER may name one driver or a comma-separated list of them.
bool driver_requested(const char* driver) {
  const char* requested = std::getenv("SDL_VIDEODRIVER");
  return requested != nullptr && std::strstr(requested, driver) != nullptr;
}

// SDL 2.26 falls back to its "offscreen" driver when no real one works (no DISPLAY, no
// Wayland, no KMS): a window then opens that nobody can see. That counts as no display,
// unless SDL_VIDEODRIVER asked for it on purpose (tests, render farms).
bool fell_back_to_invisible_driver(std::string& error) {
  const char* driver = SDL_GetCurrentVideoDriver();
  if (driver == nullptr) {
    error = "no display: SDL has no video driver";
    return true;
  }
  const bool invisible = std::strcmp(driver, "offscreen") == 0 || std::strcmp(driver, "dummy") == 0;
  if (!invisible || driver_requested(driver)) return false;
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    error = std::string("no display: DISPLAY is not set and SDL_VIDEODRIVER is not set (SDL fell back to '") + driver +
            "')";
  } else {
    error = std::string("no display: cannot open X display '") + display + "' (SDL fell back to '" + driver + "')";
  }
  return true;
}

// libwayland writes "error: XDG_RUNTIME_DIR is invalid or not set in the environment."
// to stderr, past the log, each time SDL tries its Wayland driver where no compositor can
// be named: no WAYLAND_DISPLAY and no absolute XDG_RUNTIME_DIR, as for a service started
// before the session. Wayland cannot connect there anyway, so SDL is asked to try every
// other driver, in its own order; a render.window = "required" wait then logs only its
// own lines. A user's SDL_VIDEODRIVER, and a reachable Wayland, are left as they are.
void skip_unreachable_wayland() {
  const char* requested = std::getenv("SDL_VIDEODRIVER");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const char* runtime_dir = std::getenv("XDG_RUNTIME_DIR");
  if ((requested != nullptr && *requested != '\0') || (wayland != nullptr && *wayland != '\0') ||
      (runtime_dir != nullptr && runtime_dir[0] == '/')) {
    return;
  }
  std::string others;
  for (int i = 0; i < SDL_GetNumVideoDrivers(); ++i) {
    const char* name = SDL_GetVideoDriver(i);
    if (name == nullptr || std::strcmp(name, "wayland") == 0) continue;
    if (!others.empty()) others += ',';
    others += name;
  }
  if (!others.empty()) SDL_SetHint(SDL_HINT_VIDEODRIVER, others.c_str());
}

}  // namespace

std::string list_displays() {
  const int count = SDL_GetNumVideoDisplays();
  if (count <= 0) return std::string("none (") + SDL_GetError() + ")";
  std::string list;
  for (int i = 0; i < count; ++i) {
    SDL_Rect b{};
    SDL_GetDisplayBounds(i, &b);
    const char* name = SDL_GetDisplayName(i);
    if (!list.empty()) list += "; ";
    list += std::to_string(i) + " \"" + (name != nullptr ? name : "?") + "\" " + std::to_string(b.w) + "x" +
            std::to_string(b.h) + " at " + std::to_string(b.x) + "," + std::to_string(b.y);
  }
  return list;
}

bool Platform::display_bounds(int display, SDL_Rect& bounds, std::string& error) {
  const int count = SDL_GetNumVideoDisplays();
  if (display < 0 || display >= count || SDL_GetDisplayBounds(display, &bounds) != 0) {
    error = "render.display = " + std::to_string(display) + " does not exist: there " +
            (count == 1 ? "is 1 display" : "are " + std::to_string(std::max(count, 0)) + " displays") + ": " +
            list_displays();
    return false;
  }
  return true;
}

QuitKey parse_quit_key(const std::string& name) {
  if (name == "q") return QuitKey::q;
  if (name == "none") return QuitKey::none;
  return QuitKey::escape;
}

KeyCommand key_command(const SDL_KeyboardEvent& key, QuitKey quit) {
  if (key.repeat != 0 || (key.keysym.mod & (KMOD_CTRL | KMOD_ALT | KMOD_GUI)) != 0) return KeyCommand::none;
  const SDL_Keycode code = key.keysym.sym;
  if ((quit == QuitKey::escape && code == SDLK_ESCAPE) || (quit == QuitKey::q && code == SDLK_q)) {
    return KeyCommand::quit;
  }
  switch (code) {
    case SDLK_r:
      return KeyCommand::restart;
    case SDLK_g:
      return KeyCommand::toggle_gravity;
    case SDLK_s:
      return KeyCommand::save_config;
    case SDLK_h:
      return KeyCommand::toggle_hud;
    case SDLK_p:
      return KeyCommand::toggle_panel;
    case SDLK_f:
      return KeyCommand::toggle_fullscreen;
    case SDLK_i:
      return KeyCommand::toggle_raw_overlay;
    case SDLK_w:
      return KeyCommand::toggle_warp_mode;
    default:
      return KeyCommand::none;
  }
}

void MouseGesture::handle(const SDL_Event& event, bool ui_owns_press) {
  switch (event.type) {
    case SDL_MOUSEMOTION:
      x_ = event.motion.x;
      y_ = event.motion.y;
      break;
    case SDL_MOUSEBUTTONDOWN: {
      x_ = event.button.x;
      y_ = event.button.y;
      const std::uint32_t mask = SDL_BUTTON(event.button.button) & kCurtainButtons;
      if (!ui_owns_press) {
        held_ |= mask;
        pressed_this_poll_ |= mask;
      }
      break;
    }
    case SDL_MOUSEBUTTONUP:
      x_ = event.button.x;
      y_ = event.button.y;
      held_ &= ~SDL_BUTTON(event.button.button);
      break;
    default:
      break;
  }
}

void MouseGesture::cancel() {
  held_ = 0;
  pressed_this_poll_ = 0;
}

void MouseGesture::finish_poll(const Letterbox& box, float px_per_point, std::vector<WindowEvent>& out) {
  finish_poll([&box](float x, float y) { return box.to_world(x, y); }, px_per_point, out);
}

void MouseGesture::finish_poll(const std::function<WorldPoint(float, float)>& to_world, float px_per_point,
                               std::vector<WindowEvent>& out) {
  const std::uint32_t buttons = held_ | pressed_this_poll_;
  pressed_this_poll_ = 0;
  if (buttons != 0) {
    const WorldPoint world = to_world(static_cast<float>(x_) * px_per_point, static_cast<float>(y_) * px_per_point);
    WindowEvent event;
    event.kind = WindowEvent::Kind::mouse;
    event.x = world.x;
    event.y = world.y;
    event.action = (buttons & kTearButtons) != 0 ? sim::PointerAction::tear : sim::PointerAction::influence;
    out.push_back(event);
    gesture_open_ = true;
  }
  if (held_ == 0 && gesture_open_) {
    WindowEvent up;
    up.kind = WindowEvent::Kind::mouse_up;
    out.push_back(up);
    gesture_open_ = false;
  }
}

std::unique_ptr<Platform> Platform::open(const RenderDef& def, bool gl_debug, std::string& error) {
  // The app owns SIGINT and SIGTERM (clean shutdown, the state file); SDL must not
  // replace its handlers with ones that only queue an SDL_QUIT.
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  // A fullscreen curtain on a projector must stay up when focus moves to another screen.
  SDL_SetHint(SDL_HINT_VIDEO_MINIMIZE_ON_FOCUS_LOSS, "0");

  skip_unreachable_wayland();

  std::unique_ptr<Platform> platform(new Platform());
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0) {
    error = std::string("no display: ") + SDL_GetError();
    return nullptr;
  }
  platform->video_initialised_ = true;
  if (fell_back_to_invisible_driver(error)) return nullptr;

  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  // Not forward-compatible: such contexts reject glLineWidth above 1.
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, gl_debug ? SDL_GL_CONTEXT_DEBUG_FLAG : 0);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_RED_SIZE, 8);
  SDL_GL_SetAttribute(SDL_GL_GREEN_SIZE, 8);
  SDL_GL_SetAttribute(SDL_GL_BLUE_SIZE, 8);
  SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 0);  // lines and overlays need no depth or stencil
  SDL_GL_SetAttribute(SDL_GL_STENCIL_SIZE, 0);

  SDL_Rect bounds{};
  if (!display_bounds(def.display, bounds, error)) return nullptr;
  platform->display_ = def.display;
  Uint32 flags = SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI;
  if (def.fullscreen) {
    // Created already covering the display (see set_fullscreen), then desktop fullscreen.
    flags |= SDL_WINDOW_FULLSCREEN_DESKTOP | SDL_WINDOW_BORDERLESS;
    platform->window_ = SDL_CreateWindow("curtain", bounds.x, bounds.y, bounds.w, bounds.h, flags);
  } else {
    platform->window_ = SDL_CreateWindow("curtain", static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(def.display)),
                                         static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(def.display)),
                                         def.window_width, def.window_height, flags);
  }
  if (platform->window_ == nullptr) {
    error = std::string("cannot create the window: ") + SDL_GetError();
    return nullptr;
  }
  platform->context_ = SDL_GL_CreateContext(platform->window_);
  if (platform->context_ == nullptr) {
    error = std::string("no OpenGL 3.3 core context: ") + SDL_GetError();
    return nullptr;
  }
  if (SDL_GL_MakeCurrent(platform->window_, platform->context_) != 0) {
    error = std::string("cannot make the OpenGL context current: ") + SDL_GetError();
    return nullptr;
  }
  platform->windowed_size_ = {def.window_width, def.window_height};
  platform->watch_x11_connection();
  platform->apply_vsync(def.vsync);
  SDL_ShowCursor(def.hide_cursor ? SDL_DISABLE : SDL_ENABLE);
  return platform;
}

namespace {

// Xlib's default I/O error handler prints a line and exits; this one says nothing (the
// window's display_lost event is logged), so that Xlib goes on to the exit handler below.
int on_x11_io_error(Display* /*display*/) { return 0; }

// Xlib calls this after an I/O error on the display instead of exit(1) (libX11 >= 1.7.1):
// the display is marked dead and every later Xlib call on it returns at once.
void on_x11_io_error_exit(Display* /*display*/, void* lost) { *static_cast<bool*>(lost) = true; }

}  // namespace

void Platform::watch_x11_connection() {
  SDL_SysWMinfo info;
  SDL_VERSION(&info.version);
  if (SDL_GetWindowWMInfo(window_, &info) != SDL_TRUE || info.subsystem != SDL_SYSWM_X11) return;
  XSetIOErrorHandler(&on_x11_io_error);
  XSetIOErrorExitHandler(info.info.x11.display, &on_x11_io_error_exit, &display_lost_);
  x11_fd_ = ConnectionNumber(info.info.x11.display);
}

bool Platform::display_lost() {
  if (display_lost_ || x11_fd_ < 0) return display_lost_;
  // A server that died or closed the connection hangs the socket up: seen here before any
  // SDL or GL call writes to it.
  pollfd p{x11_fd_, POLLRDHUP, 0};
  if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL)) != 0) display_lost_ = true;
  return display_lost_;
}

Platform::~Platform() {
  if (display_lost_) return;  // SDL and GL would talk to a dead server: the process's exit frees them
  if (context_ != nullptr) SDL_GL_DeleteContext(context_);
  if (window_ != nullptr) SDL_DestroyWindow(window_);
  // Only the video subsystem: the app may use other parts of SDL, and SDL counts inits.
  if (video_initialised_) SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

std::string Platform::video_driver() const {
  const char* driver = SDL_GetCurrentVideoDriver();
  return driver != nullptr ? driver : "";
}

std::array<int, 2> Platform::framebuffer_size() const {
  int w = 0, h = 0;
  SDL_GL_GetDrawableSize(window_, &w, &h);
  return {w, h};
}

float Platform::px_per_point() const {
  int points_w = 0, points_h = 0;
  SDL_GetWindowSize(window_, &points_w, &points_h);
  const int pixels_w = framebuffer_size()[0];
  return points_w > 0 && pixels_w > 0 ? static_cast<float>(pixels_w) / static_cast<float>(points_w) : 1.0f;
}

void Platform::apply_vsync(bool on) {
  // Refused by some drivers (and meaningless offscreen); the frame loop works either way.
  SDL_GL_SetSwapInterval(on ? 1 : 0);
}

bool Platform::fullscreen() const { return (SDL_GetWindowFlags(window_) & SDL_WINDOW_FULLSCREEN_DESKTOP) != 0; }

bool Platform::visible() const {
  return (SDL_GetWindowFlags(window_) & (SDL_WINDOW_MINIMIZED | SDL_WINDOW_HIDDEN)) == 0;
}

void Platform::set_fullscreen(bool on) {
  if (on == fullscreen()) return;
  if (on) {
    SDL_Rect bounds{};
    std::string error;
    if (!display_bounds(display_, bounds, error)) return;  // the display went away: stay a window
    // Remember the size the user may have dragged the window to.
    SDL_GetWindowSize(window_, &windowed_size_[0], &windowed_size_[1]);
    // Make the window cover the display itself first. Desktop fullscreen is a request to
    // the window manager (_NET_WM_STATE_FULLSCREEN); on an X server without one nobody
    // grants it, the X window keeps its 640 × 480, yet SDL reports the display's size as
    // the window's and the drawable's, so the picture lands a quarter of it in a black
    // frame. A borderless window on the display's bounds is right with a WM and without.
    SDL_SetWindowBordered(window_, SDL_FALSE);
    SDL_SetWindowPosition(window_, bounds.x, bounds.y);
    SDL_SetWindowSize(window_, bounds.w, bounds.h);
    SDL_SetWindowFullscreen(window_, SDL_WINDOW_FULLSCREEN_DESKTOP);
  } else {
    SDL_SetWindowFullscreen(window_, 0);
    SDL_SetWindowBordered(window_, SDL_TRUE);
    SDL_SetWindowSize(window_, windowed_size_[0], windowed_size_[1]);
    SDL_SetWindowPosition(window_, static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(display_)),
                          static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(display_)));
  }
}

void Platform::cover(const SDL_Rect& rect) {
  if (fullscreen()) SDL_SetWindowFullscreen(window_, 0);
  SDL_SetWindowBordered(window_, SDL_FALSE);
  SDL_SetWindowPosition(window_, rect.x, rect.y);
  SDL_SetWindowSize(window_, rect.w, rect.h);
  windowed_size_ = {rect.w, rect.h};
}

void Platform::apply(const RenderDef& def, const RenderDef& previous) {
  if (def.vsync != previous.vsync) apply_vsync(def.vsync);
  SDL_ShowCursor(def.hide_cursor ? SDL_DISABLE : SDL_ENABLE);

  const bool was_fullscreen = fullscreen();
  SDL_Rect bounds{};
  std::string error;
  // A display that does not exist leaves the window where it is (Window::apply cannot
  // fail; at start the same setting is an error).
  if (def.display != previous.display && display_bounds(def.display, bounds, error)) {
    // A fullscreen window moves between displays only as a window.
    if (was_fullscreen) set_fullscreen(false);
    display_ = def.display;
    SDL_SetWindowPosition(window_, static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(display_)),
                          static_cast<int>(SDL_WINDOWPOS_CENTERED_DISPLAY(display_)));
    if (was_fullscreen) set_fullscreen(true);
  }
  if (def.window_width != previous.window_width || def.window_height != previous.window_height) {
    windowed_size_ = {def.window_width, def.window_height};
    if (!fullscreen()) SDL_SetWindowSize(window_, def.window_width, def.window_height);
  }
  if (def.fullscreen != previous.fullscreen) set_fullscreen(def.fullscreen);
}

}  // namespace curtain::render
