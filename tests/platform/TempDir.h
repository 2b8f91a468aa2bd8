// A fresh empty folder for a platform test, under the system's temporary folder.
#pragma once

#include <filesystem>
#include <string>

namespace shroud::platform::test {

inline std::filesystem::path fresh_dir(const std::string& name) {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / ("shroud_platform_test_" + name);
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

} // namespace shroud::platform::test
