#pragma once
// Per-region (per-pass) GPU times from timestamp queries, for several frames in flight.
//
// Use, per frame slot `f` (0 <= f < frames_in_flight), after the fence of the frame that last used
// slot f has been waited on:
//     timer.read(f, times_ms);        // times of that earlier frame, if they are available
//     timer.begin_frame(cmd, f);      // outside a render pass, before any begin()/end() of this frame
//     timer.begin(cmd, pass); ... record the pass ...; timer.end(cmd, pass);
// Each region may be timed at most once per frame, with begin() and end() in that order, in command
// buffers submitted to Context::queue(). No allocation after construction.
//
// Both timestamps are written at VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT (the synchronization2 form of
// BOTTOM_OF_PIPE for a timestamp): begin() is written once all earlier commands have finished, end()
// once the region's commands have finished. Regions recorded back to back thus tile the frame, and a
// region's time includes waiting for its own barriers. A query write is not a barrier: it does not
// stall the work that follows.

#include "engine/vk/Context.h"
#include "engine/vk/Unique.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <vector>

namespace shroud::vk {

class GpuTimer {
  public:
    // Creates one query pool of 2 * max_regions * frames_in_flight timestamps. When the queue has no
    // timestamps (Context::timestamp_valid_bits() == 0) the timer records nothing and read() returns
    // false. Preconditions: max_regions > 0, frames_in_flight > 0.
    GpuTimer(Context& context, uint32_t max_regions, uint32_t frames_in_flight);
    GpuTimer(const GpuTimer&) = delete;
    GpuTimer& operator=(const GpuTimer&) = delete;

    bool supported() const { return static_cast<bool>(pool_); }
    uint32_t max_regions() const { return max_regions_; }
    uint32_t frames_in_flight() const { return frames_; }

    // Resets the slot's queries (vkCmdResetQueryPool) and forgets which regions it had timed.
    void begin_frame(VkCommandBuffer cmd, uint32_t frame_index);
    // Precondition: region < max_regions(), begin_frame() recorded earlier for this frame.
    void begin(VkCommandBuffer cmd, uint32_t region);
    void end(VkCommandBuffer cmd, uint32_t region);

    // Fetches the times of the last frame recorded into slot `frame_index`, without waiting, in
    // milliseconds: ms_out[r] for region r < min(ms_out.size(), max_regions()); regions not timed in
    // that frame read 0. Returns false, leaving ms_out unchanged, when the slot was never recorded or
    // when any timed region's results are not available yet (the GPU has not finished that frame).
    bool read(uint32_t frame_index, std::span<double> ms_out);

  private:
    Context& context_;
    Unique<vkDestroyQueryPool> pool_;
    uint32_t max_regions_ = 0;
    uint32_t frames_ = 0;
    uint32_t current_frame_ = 0;
    uint64_t valid_mask_ = 0;
    std::vector<uint8_t> timed_;    // [frame * max_regions + region]: 1 when begin() and end() were recorded
    std::vector<uint8_t> recorded_; // [frame]: 1 once begin_frame() was recorded for it
    std::vector<uint64_t> results_; // scratch: (value, availability) pairs for one frame
};

} // namespace shroud::vk
