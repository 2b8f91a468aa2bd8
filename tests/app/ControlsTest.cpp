// The window's controls as events (game/Input.h), with made-up event lists as one slow frame would
// deliver them: a tap or click shorter than a frame is never lost, a click stays a click whatever the
// cursor does after the release, the drag threshold, the overlay taking the mouse, the queue's bound.
#include "game/Input.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace shroud::game {
namespace {

struct Recorder final : ControlSink {
    std::vector<std::string> log;
    void click(glm::dvec2 at, bool add) override {
        log.push_back("click " + std::to_string(int(at.x)) + "," + std::to_string(int(at.y)) + (add ? " add" : ""));
    }
    void box(glm::dvec2 a, glm::dvec2 b, bool add) override {
        log.push_back("box " + std::to_string(int(a.x)) + "," + std::to_string(int(a.y)) + " " +
                      std::to_string(int(b.x)) + "," + std::to_string(int(b.y)) + (add ? " add" : ""));
    }
    void order(glm::dvec2 at) override {
        log.push_back("order " + std::to_string(int(at.x)) + "," + std::to_string(int(at.y)));
    }
    void zoom(double steps, glm::dvec2 at) override {
        log.push_back("zoom " + std::to_string(int(steps)) + " at " + std::to_string(int(at.x)));
    }
    void key(int k, int mods) override {
        log.push_back("key " + std::to_string(k) + ((mods & GLFW_MOD_CONTROL) ? " ctrl" : ""));
    }
};

InputEvent move(double x, double y) {
    InputEvent e;
    e.kind = InputEvent::Kind::cursor;
    e.cursor = {x, y};
    return e;
}
InputEvent button(int b, bool press, double x, double y, int mods = 0) {
    InputEvent e;
    e.kind = InputEvent::Kind::button;
    e.code = b;
    e.press = press;
    e.cursor = {x, y};
    e.mods = mods;
    return e;
}
InputEvent key(int k, bool press, int mods = 0, bool repeat = false) {
    InputEvent e;
    e.kind = InputEvent::Kind::key;
    e.code = k;
    e.press = press;
    e.mods = mods;
    e.repeat = repeat;
    return e;
}

TEST(Controls, TwentyTapsInOneFrameAreTwentyPresses) {
    std::vector<InputEvent> frame;
    for (int i = 0; i < 20; ++i) {
        frame.push_back(key(GLFW_KEY_F1, true));
        frame.push_back(key(GLFW_KEY_F1, false));
    }
    Controls c;
    Recorder r;
    c.consume(frame, false, false, r);
    ASSERT_EQ(r.log.size(), 20u);
    for (const std::string& line : r.log) EXPECT_EQ(line, "key " + std::to_string(GLFW_KEY_F1));
    c.consume({}, false, false, r);
    EXPECT_FALSE(c.held(GLFW_KEY_F1)) << "released within the last frame: not held in the next";
}

TEST(Controls, ATapShorterThanAFrameStillCountsAsHeldForThatFrame) {
    Controls c;
    Recorder r;
    const std::vector<InputEvent> tap = {key(GLFW_KEY_W, true), key(GLFW_KEY_W, false)};
    c.consume(tap, false, false, r);
    EXPECT_TRUE(c.held(GLFW_KEY_W));
    c.consume({}, false, false, r);
    EXPECT_FALSE(c.held(GLFW_KEY_W)) << "only for the frame it happened in";
    const std::vector<InputEvent> press = {key(GLFW_KEY_W, true)};
    c.consume(press, false, false, r);
    c.consume({}, false, false, r);
    EXPECT_TRUE(c.held(GLFW_KEY_W)) << "held across frames until released";
    const std::vector<InputEvent> repeat = {key(GLFW_KEY_W, true, 0, true)};
    r.log.clear();
    c.consume(repeat, false, false, r);
    EXPECT_TRUE(r.log.empty()) << "a key repeat is not a new press";
}

TEST(Controls, AClickFollowedAtOnceByAMoveIsAClickWhereTheButtonWentDown) {
    Controls c;
    Recorder r;
    // All in one slow frame: press, release, then the mouse moves far away.
    const std::vector<InputEvent> frame = {move(100, 200), button(GLFW_MOUSE_BUTTON_LEFT, true, 100, 200),
                                           button(GLFW_MOUSE_BUTTON_LEFT, false, 102, 201), move(500, 400)};
    c.consume(frame, false, false, r);
    ASSERT_EQ(r.log.size(), 1u);
    EXPECT_EQ(r.log[0], "click 100,200");
    EXPECT_FALSE(c.dragging());
}

TEST(Controls, PastTheDragThresholdAPressIsABoxSelection) {
    Controls c;
    Recorder r;
    const double t = Controls::kDragThreshold;
    std::vector<InputEvent> frame = {button(GLFW_MOUSE_BUTTON_LEFT, true, 100, 100), move(100 + t, 100)};
    c.consume(frame, false, false, r);
    EXPECT_FALSE(c.dragging()) << "at the threshold: still a click";
    frame = {move(100 + t + 1, 100)};
    c.consume(frame, false, false, r);
    EXPECT_TRUE(c.dragging());
    EXPECT_EQ(c.drag_from(), glm::dvec2(100, 100));
    frame = {move(300, 250), button(GLFW_MOUSE_BUTTON_LEFT, false, 300, 250, GLFW_MOD_SHIFT)};
    c.consume(frame, false, false, r);
    ASSERT_EQ(r.log.size(), 1u);
    EXPECT_EQ(r.log[0], "box 100,100 300,250 add");
    // A drag that comes back to where it started is still a box (it went past the threshold).
    r.log.clear();
    frame = {button(GLFW_MOUSE_BUTTON_LEFT, true, 10, 10), move(60, 60), move(11, 10),
             button(GLFW_MOUSE_BUTTON_LEFT, false, 11, 10)};
    c.consume(frame, false, false, r);
    ASSERT_EQ(r.log.size(), 1u);
    EXPECT_EQ(r.log[0], "box 10,10 11,10");
}

TEST(Controls, EventsKeepTheirOrderAndPositions) {
    Controls c;
    Recorder r;
    InputEvent wheel;
    wheel.kind = InputEvent::Kind::scroll;
    wheel.scroll = 2;
    wheel.cursor = {40, 50};
    const std::vector<InputEvent> frame = {
        button(GLFW_MOUSE_BUTTON_LEFT, true, 10, 10),  button(GLFW_MOUSE_BUTTON_LEFT, false, 10, 10),
        button(GLFW_MOUSE_BUTTON_RIGHT, true, 30, 40), button(GLFW_MOUSE_BUTTON_RIGHT, false, 30, 40),
        wheel,
        key(GLFW_KEY_A, true, GLFW_MOD_CONTROL),       key(GLFW_KEY_A, false),
        button(GLFW_MOUSE_BUTTON_LEFT, true, 70, 80),  button(GLFW_MOUSE_BUTTON_LEFT, false, 70, 80)};
    c.consume(frame, false, false, r);
    const std::vector<std::string> want = {"click 10,10", "order 30,40", "zoom 2 at 40",
                                           "key " + std::to_string(GLFW_KEY_A) + " ctrl", "click 70,80"};
    EXPECT_EQ(r.log, want);
}

TEST(Controls, TheOverlayTakesPressesButReleasesAlwaysArrive) {
    Controls c;
    Recorder r;
    std::vector<InputEvent> frame = {key(GLFW_KEY_W, true), button(GLFW_MOUSE_BUTTON_RIGHT, true, 1, 1)};
    c.consume(frame, false, false, r);
    EXPECT_TRUE(c.held(GLFW_KEY_W));
    // Now over the panel / typing in it: presses are the overlay's, the release still lets go.
    r.log.clear();
    frame = {key(GLFW_KEY_W, false), key(GLFW_KEY_F1, true), button(GLFW_MOUSE_BUTTON_LEFT, true, 5, 5),
             button(GLFW_MOUSE_BUTTON_LEFT, false, 5, 5), button(GLFW_MOUSE_BUTTON_RIGHT, true, 5, 5)};
    c.consume(frame, true, true, r);
    EXPECT_TRUE(r.log.empty());
    c.consume({}, false, false, r);
    EXPECT_FALSE(c.held(GLFW_KEY_W));
    // Focus lost while a key is down: its release never comes.
    frame = {key(GLFW_KEY_D, true)};
    c.consume(frame, false, false, r);
    InputEvent lost;
    lost.kind = InputEvent::Kind::focus_lost;
    frame = {lost};
    c.consume(frame, false, false, r);
    c.consume({}, false, false, r);
    EXPECT_FALSE(c.held(GLFW_KEY_D));
}

TEST(InputQueue, IsBoundedAndMergesMoves) {
    InputQueue q;
    for (int i = 0; i < 100; ++i) q.push(move(i, i));
    std::vector<InputEvent> out;
    q.take(out);
    ASSERT_EQ(out.size(), 1u) << "consecutive moves merge into the last";
    EXPECT_EQ(out[0].cursor, glm::dvec2(99, 99));
    for (size_t i = 0; i < InputQueue::kCapacity + 10; ++i) q.push(key(GLFW_KEY_X, i % 2 == 0));
    q.take(out);
    EXPECT_EQ(out.size(), InputQueue::kCapacity);
    EXPECT_EQ(q.dropped(), 10u);
    q.take(out);
    EXPECT_TRUE(out.empty());
}

} // namespace
} // namespace shroud::game
