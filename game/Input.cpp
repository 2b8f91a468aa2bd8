#include "game/Input.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>

namespace shroud::game {
namespace {

InputQueue* queue_of(GLFWwindow* w) {
    return static_cast<InputQueue*>(glfwGetWindowUserPointer(w));
}

// Where the cursor was when the event came: the last position the cursor callback reported. (Not
// glfwGetCursorPos, which on X11 asks the server for the pointer's position now, after every event
// still queued: a click followed at once by a move would land where the move went.)
glm::dvec2 cursor_of(GLFWwindow* w) {
    return queue_of(w)->cursor();
}

void on_key(GLFWwindow* w, int key, int, int action, int mods) {
    InputQueue* q = queue_of(w);
    if (!q || key < 0) return; // GLFW_KEY_UNKNOWN
    InputEvent e;
    e.kind = InputEvent::Kind::key;
    e.code = key;
    e.press = action != GLFW_RELEASE;
    e.repeat = action == GLFW_REPEAT;
    e.mods = mods;
    e.cursor = cursor_of(w);
    q->push(e);
}

void on_button(GLFWwindow* w, int button, int action, int mods) {
    InputQueue* q = queue_of(w);
    if (!q) return;
    InputEvent e;
    e.kind = InputEvent::Kind::button;
    e.code = button;
    e.press = action == GLFW_PRESS;
    e.mods = mods;
    e.cursor = cursor_of(w); // where GLFW has the cursor after the events before this one
    q->push(e);
}

void on_scroll(GLFWwindow* w, double, double dy) {
    InputQueue* q = queue_of(w);
    if (!q) return;
    InputEvent e;
    e.kind = InputEvent::Kind::scroll;
    e.scroll = dy;
    e.cursor = cursor_of(w);
    q->push(e);
}

void on_cursor(GLFWwindow* w, double x, double y) {
    InputQueue* q = queue_of(w);
    if (!q) return;
    q->set_cursor({x, y});
    InputEvent e;
    e.kind = InputEvent::Kind::cursor;
    e.cursor = {x, y};
    q->push(e);
}

void on_focus(GLFWwindow* w, int focused) {
    InputQueue* q = queue_of(w);
    if (!q || focused) return;
    InputEvent e;
    e.kind = InputEvent::Kind::focus_lost;
    e.cursor = cursor_of(w);
    q->push(e);
}

} // namespace

InputQueue::InputQueue() {
    events_.reserve(kCapacity);
}

InputQueue::~InputQueue() {
    if (window_ && glfwGetWindowUserPointer(window_) == this) glfwSetWindowUserPointer(window_, nullptr);
}

void InputQueue::attach(GLFWwindow* window) {
    window_ = window;
    glfwGetCursorPos(window, &cursor_.x, &cursor_.y);
    glfwSetWindowUserPointer(window, this);
    glfwSetKeyCallback(window, on_key);
    glfwSetMouseButtonCallback(window, on_button);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetCursorPosCallback(window, on_cursor);
    glfwSetWindowFocusCallback(window, on_focus);
}

void InputQueue::push(const InputEvent& e) {
    if (e.kind == InputEvent::Kind::cursor && !events_.empty() &&
        events_.back().kind == InputEvent::Kind::cursor) {
        events_.back() = e; // consecutive moves: only the last position matters
        return;
    }
    if (events_.size() >= kCapacity) {
        ++dropped_;
        return;
    }
    events_.push_back(e);
}

void InputQueue::take(std::vector<InputEvent>& out) {
    out.clear();
    out.swap(events_);
    if (events_.capacity() < kCapacity) events_.reserve(kCapacity);
}

bool Controls::held(int key) const {
    return key >= 0 && key < kKeys && held_frame_[size_t(key)];
}

void Controls::consume(std::span<const InputEvent> events, bool ui_mouse, bool ui_keys, ControlSink& sink) {
    held_frame_ = down_;
    for (const InputEvent& e : events) {
        switch (e.kind) {
        case InputEvent::Kind::cursor:
            cursor_ = e.cursor;
            if (left_down_ && !dragging_) {
                const glm::dvec2 d = glm::abs(cursor_ - press_at_);
                dragging_ = std::max(d.x, d.y) > kDragThreshold;
            }
            break;
        case InputEvent::Kind::key:
            if (e.code >= kKeys) break;
            if (!e.press) {
                down_[size_t(e.code)] = false;
                break;
            }
            if (ui_keys) break;
            down_[size_t(e.code)] = true;
            held_frame_[size_t(e.code)] = true;
            if (!e.repeat) sink.key(e.code, e.mods);
            break;
        case InputEvent::Kind::button:
            cursor_ = e.cursor;
            if (e.code == GLFW_MOUSE_BUTTON_LEFT) {
                if (e.press) {
                    if (ui_mouse) break;
                    left_down_ = true;
                    dragging_ = false;
                    press_at_ = e.cursor;
                } else if (left_down_) {
                    left_down_ = false;
                    const glm::dvec2 d = glm::abs(e.cursor - press_at_);
                    const bool add = (e.mods & GLFW_MOD_SHIFT) != 0;
                    if (dragging_ || std::max(d.x, d.y) > kDragThreshold)
                        sink.box(press_at_, e.cursor, add);
                    else
                        sink.click(press_at_, add);
                    dragging_ = false;
                }
            } else if (e.code == GLFW_MOUSE_BUTTON_RIGHT && e.press && !ui_mouse) {
                sink.order(e.cursor);
            }
            break;
        case InputEvent::Kind::scroll:
            if (!ui_mouse && std::isfinite(e.scroll) && e.scroll != 0.0) sink.zoom(e.scroll, e.cursor);
            break;
        case InputEvent::Kind::focus_lost:
            // Releases that happen while another window has the focus never arrive.
            down_.fill(false);
            left_down_ = dragging_ = false;
            break;
        }
    }
}

} // namespace shroud::game
