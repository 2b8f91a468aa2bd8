// The one way every program ends on a failure no code path expected: std::bad_alloc (memory ran
// out, or an address-space limit), a Vulkan call that failed (vk::VulkanError: out of device memory,
// a lost device) or any other exception becomes "PROGRAM: error: WHAT" on stderr and exit status 1,
// never an abort. Programmer errors (SHROUD_ASSERT) still abort.
#pragma once

#include <cstdio>
#include <exception>
#include <new>

namespace shroud::platform {

template <class Body>
int guarded_main(const char* program, Body&& body) {
    try {
        return body();
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "%s: error: out of memory\n", program);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    }
    std::fflush(stderr);
    return 1;
}

} // namespace shroud::platform
