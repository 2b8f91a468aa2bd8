// Input as events. GLFW's callbacks queue every key and button press and release, every wheel step
// and cursor move, each with the cursor position and modifiers it came with (InputQueue); once a
// frame, Controls consumes them in order and turns them into the game's actions. Nothing shorter than
// a frame is lost and a click stays a click at any frame rate: a press and its release within one
// frame still make a click, at the press's position, whatever the cursor did after the release.
//
// Controls is plain logic (no window), so tests drive it with made-up events; the window loop
// (game/Window.cpp) feeds it the queue. ImGui sees the same events: its GLFW backend, installed after
// the queue, chains to the queue's callbacks.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

struct GLFWwindow;

namespace shroud::game {

struct InputEvent {
    enum class Kind : uint8_t { key, button, scroll, cursor, focus_lost };
    Kind kind = Kind::cursor;
    int code = 0;       // GLFW key or mouse button
    bool press = false; // key / button: pressed (or repeated) rather than released
    bool repeat = false;
    int mods = 0;           // GLFW_MOD_* at the time
    glm::dvec2 cursor{0.0}; // window coordinates when it happened
    double scroll = 0.0;    // wheel steps (+ = away from the user)
};

// The events since the last take(). Bounded: past kCapacity, cursor moves are merged into the last
// one and other events are dropped (and counted), so a stalled frame cannot grow it without limit.
class InputQueue {
  public:
    static constexpr size_t kCapacity = 4096;

    InputQueue();
    ~InputQueue();
    InputQueue(const InputQueue&) = delete;
    InputQueue& operator=(const InputQueue&) = delete;

    // Installs the key, button, scroll, cursor and focus callbacks on `window` (before ImGui's backend
    // is initialised, so that it chains to them) and keeps the queue in the window's user pointer.
    void attach(GLFWwindow* window);
    void push(const InputEvent& e);
    // Swaps the queued events into `out` (cleared first); the queue starts empty again.
    void take(std::vector<InputEvent>& out);
    uint64_t dropped() const { return dropped_; }
    // The cursor as the events so far have moved it (window coordinates).
    glm::dvec2 cursor() const { return cursor_; }
    void set_cursor(glm::dvec2 p) { cursor_ = p; }

  private:
    GLFWwindow* window_ = nullptr;
    glm::dvec2 cursor_{0.0};
    std::vector<InputEvent> events_;
    uint64_t dropped_ = 0;
};

// What the controls ask the game to do, in the order the events came.
class ControlSink {
  public:
    virtual ~ControlSink() = default;
    virtual void click(glm::dvec2 at, bool add) = 0;                // select the unit under `at`
    virtual void box(glm::dvec2 from, glm::dvec2 to, bool add) = 0; // select inside the rectangle
    virtual void order(glm::dvec2 at) = 0;                          // move the selection to `at`
    virtual void zoom(double steps, glm::dvec2 at) = 0;             // wheel, towards `at`
    virtual void key(int key, int mods) = 0; // a press (not a repeat) of any key, for shortcuts
};

class Controls {
  public:
    // How far (pixels, Chebyshev) the cursor may move between a left press and its release for it to
    // be a click; beyond it the press starts a box selection.
    static constexpr double kDragThreshold = 5.0;

    // Consumes one frame's events. `ui_mouse` / `ui_keys`: the overlay wants the mouse / keyboard
    // this frame: presses it takes do not reach the game (releases always update what is held, so
    // nothing sticks down).
    void consume(std::span<const InputEvent> events, bool ui_mouse, bool ui_keys, ControlSink& sink);

    // A key counts as held this frame if it was down at any moment of it (a tap shorter than a frame
    // still pans for one frame).
    bool held(int key) const;
    glm::dvec2 cursor() const { return cursor_; }
    // A box selection in progress: its corner where the button went down.
    bool dragging() const { return dragging_; }
    glm::dvec2 drag_from() const { return press_at_; }
    bool left_down() const { return left_down_; }

  private:
    static constexpr int kKeys = 512; // > GLFW_KEY_LAST
    std::array<bool, kKeys> down_{};
    std::array<bool, kKeys> held_frame_{};
    glm::dvec2 cursor_{0.0};
    glm::dvec2 press_at_{0.0};
    bool left_down_ = false, dragging_ = false;
};

} // namespace shroud::game
