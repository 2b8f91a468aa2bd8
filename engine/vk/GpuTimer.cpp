#include "engine/vk/GpuTimer.h"

#include "engine/vk/Check.h"

#include <algorithm>

namespace shroud::vk {

GpuTimer::GpuTimer(Context& context, uint32_t max_regions, uint32_t frames_in_flight)
    : context_(context), max_regions_(max_regions), frames_(frames_in_flight) {
    SHROUD_ASSERT(max_regions > 0 && frames_in_flight > 0,
                  "GpuTimer: max_regions and frames_in_flight must be > 0");
    timed_.assign(size_t(max_regions) * frames_in_flight, 0);
    recorded_.assign(frames_in_flight, 0);
    results_.assign(size_t(max_regions) * 2 * 2, 0);
    const uint32_t bits = context.timestamp_valid_bits();
    if (bits == 0) return;
    valid_mask_ = bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = 2 * max_regions * frames_in_flight;
    VkQueryPool pool = VK_NULL_HANDLE;
    SHROUD_VK_CHECK(vkCreateQueryPool(context.device(), &info, nullptr, &pool));
    pool_ = {context.device(), pool};
    context.set_name(pool, "GpuTimer timestamps");
}

void GpuTimer::begin_frame(VkCommandBuffer cmd, uint32_t frame_index) {
    SHROUD_ASSERT(frame_index < frames_, "GpuTimer::begin_frame: frame_index out of range");
    current_frame_ = frame_index;
    std::fill_n(timed_.begin() + size_t(frame_index) * max_regions_, max_regions_, uint8_t(0));
    if (!pool_) return;
    recorded_[frame_index] = 1;
    vkCmdResetQueryPool(cmd, pool_.get(), frame_index * max_regions_ * 2, max_regions_ * 2);
}

void GpuTimer::begin(VkCommandBuffer cmd, uint32_t region) {
    SHROUD_ASSERT(region < max_regions_, "GpuTimer::begin: region out of range");
    if (!pool_) return;
    const uint32_t query = (current_frame_ * max_regions_ + region) * 2;
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_.get(), query);
}

void GpuTimer::end(VkCommandBuffer cmd, uint32_t region) {
    SHROUD_ASSERT(region < max_regions_, "GpuTimer::end: region out of range");
    if (!pool_) return;
    const uint32_t query = (current_frame_ * max_regions_ + region) * 2 + 1;
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_.get(), query);
    timed_[size_t(current_frame_) * max_regions_ + region] = 1;
}

bool GpuTimer::read(uint32_t frame_index, std::span<double> ms_out) {
    SHROUD_ASSERT(frame_index < frames_, "GpuTimer::read: frame_index out of range");
    if (!pool_ || !recorded_[frame_index]) return false;
    const uint8_t* timed = timed_.data() + size_t(frame_index) * max_regions_;
    const uint32_t count = std::min<uint32_t>(max_regions_, static_cast<uint32_t>(ms_out.size()));
    // Fetch only the timed regions: the others may never have been written since their reset.
    for (uint32_t r = 0; r < count; ++r) {
        if (!timed[r]) continue;
        uint64_t* pair = results_.data() + size_t(r) * 4; // begin value, begin avail, end value, end avail
        const VkResult result = vkGetQueryPoolResults(
            context_.device(), pool_.get(), (frame_index * max_regions_ + r) * 2, 2, 4 * sizeof(uint64_t),
            pair, 2 * sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT);
        if (result == VK_NOT_READY) return false;
        SHROUD_VK_CHECK(result);
        if (pair[1] == 0 || pair[3] == 0) return false;
    }
    const double ns_per_tick = context_.timestamp_period_ns();
    for (uint32_t r = 0; r < count; ++r) {
        if (!timed[r]) {
            ms_out[r] = 0.0;
            continue;
        }
        const uint64_t* pair = results_.data() + size_t(r) * 4;
        const uint64_t ticks = ((pair[2] & valid_mask_) - (pair[0] & valid_mask_)) & valid_mask_; // wraps
        ms_out[r] = double(ticks) * ns_per_tick * 1e-6;
    }
    return true;
}

} // namespace shroud::vk
