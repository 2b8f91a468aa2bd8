// shroud-assetgen: writes every model of the RTS scene (terrain, units, buildings, props) as glTF 2.0
// into a folder, by default assets/models of the source tree. Deterministic: the same bytes every run.
//
//   shroud-assetgen <output folder>
#include "engine/platform/Main.h"
#include "Models.h"
#include "engine/platform/CommandLine.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

namespace {

struct Output {
    const char* stem;
    shroud::assetgen::Document (*build)();
    shroud::assetgen::Container container;
};

} // namespace

namespace {
int run(int argc, char** argv) {
    using namespace shroud::assetgen;
    std::string folder;
    CLI::App app("Writes every model of the RTS scene as glTF 2.0 into a folder (docs/ASSETS.md).",
                 "shroud-assetgen");
    shroud::platform::configure_app(app);
    app.add_option("folder", folder, "the output folder, e.g. assets/models")->required();
    if (const std::optional<int> status = shroud::platform::parse_or_exit(app, argc, argv)) return *status;
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) {
        std::fprintf(stderr, "%s: error: cannot create the folder: %s\n", folder.c_str(),
                     ec.message().c_str());
        return 1;
    }
    const Output outputs[] = {
        {"terrain", terrain, Container::glb},
        {"worker", worker, Container::gltf_embedded},
        {"marine", marine, Container::gltf_external_bin},
        {"tank", tank, Container::glb},
        {"command_center", command_center, Container::glb},
        {"barracks", barracks, Container::gltf_embedded},
        {"rock", rock, Container::glb},
        {"crystal", crystal, Container::gltf_embedded},
        {"wall", wall, Container::glb},
    };
    for (const Output& o : outputs) {
        std::string error;
        if (!write_gltf(o.build(), folder, o.stem, o.container, &error)) {
            std::fprintf(stderr, "%s\n", error.c_str());
            return 1;
        }
    }
    return 0;
}
} // namespace

int main(int argc, char** argv) {
    return shroud::platform::guarded_main("shroud-assetgen", [&] { return run(argc, argv); });
}
