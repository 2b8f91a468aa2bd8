// Hot reload during a running session: a broken graph file and a broken shader keep the last good
// graph running and report file:line errors; a fixed file is picked up; a shader compiler that
// crashes does not take the program down. The session is headless with --watch (the window loop
// polls the same way), on copies of the graphs and shaders in a temp folder.
#include "Spawn.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>

namespace shroud::test {
namespace {

namespace fs = std::filesystem;

const std::string kRts = SHROUD_RTS_PATH;

void write(const std::string& path, const std::string& text) {
    // Write a new file and rename it over the old one, as editors do; the mtime changes.
    std::ofstream(path + ".new") << text;
    fs::rename(path + ".new", path);
}

size_t count(const std::string& s, const std::string& what) {
    size_t n = 0;
    for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

struct Session {
    std::string dir, graphs, shaders;
    Child child;

    void start(const std::string& name, const std::vector<std::string>& env,
               const std::string& graph = "rts.toml") {
        dir = temp_dir(name);
        graphs = dir + "/graphs";
        shaders = dir + "/shaders";
        fs::copy(std::string(SHROUD_SOURCE_DIR) + "/assets/graphs", graphs, fs::copy_options::recursive);
        fs::copy(std::string(SHROUD_SOURCE_DIR) + "/shaders", shaders, fs::copy_options::recursive);
        child = spawn({kRts, "--headless", "--watch", "--benchmark", "--frames", "1000000", "--width", "160",
                       "--height", "90", "--graph", graphs + "/" + graph, "--shaders", shaders, "--out",
                       dir + "/out"},
                      env, dir, "session");
        ASSERT_TRUE(wait_for(
            child.err_path, [](const std::string& s) { return s.find("frame 0") != std::string::npos; },
            std::chrono::seconds(30)))
            << read_file(child.err_path);
    }
    // Waits until `what` appears in stderr, then until at least one more frame was rendered after it.
    bool expect_and_keep_running(const std::string& what) {
        size_t frames_before = 0;
        const bool seen = wait_for(
            child.err_path,
            [&](const std::string& s) {
                const size_t p = s.find(what);
                if (p == std::string::npos) return false;
                frames_before = count(s.substr(0, p), "shroud-rts: frame ");
                return true;
            },
            std::chrono::seconds(20));
        if (!seen) return false;
        return wait_for(
            child.err_path,
            [&](const std::string& s) { return count(s, "shroud-rts: frame ") > frames_before; },
            std::chrono::seconds(20));
    }
    Exit stop() {
        ::kill(child.pid, SIGTERM);
        return wait(child, std::chrono::seconds(20));
    }
};

TEST(HotReload, BrokenGraphAndShaderKeepTheLastGoodGraph) {
    Session s;
    ASSERT_NO_FATAL_FAILURE(
        s.start("reload", {"SHROUD_VALIDATION=1", std::string("SHROUD_SHADERC=") + SHROUD_SHADERC_PATH}));
    const std::string graph = s.graphs + "/rts.toml";
    const std::string good_graph = read_file(graph);

    // A graph naming a resource that does not exist: file:line:col, the old graph keeps rendering.
    std::string broken = good_graph;
    broken.replace(broken.find("out = \"swapchain\""), 17, "out = \"swapchian\"");
    write(graph, broken);
    EXPECT_TRUE(s.expect_and_keep_running("keeps running")) << read_file(s.child.err_path);
    EXPECT_TRUE(
        std::regex_search(read_file(s.child.err_path), std::regex("rts\\.toml:\\d+:\\d+: .*swapchian")))
        << read_file(s.child.err_path);

    // A TOML syntax error in an included file.
    const std::string sc2 = s.graphs + "/sc2.toml";
    const std::string good_sc2 = read_file(sc2);
    write(graph, good_graph);
    EXPECT_TRUE(s.expect_and_keep_running("hot reload: reloaded rts.toml")) << read_file(s.child.err_path);
    write(sc2, good_sc2 + "\n[passes.blur_x\n");
    EXPECT_TRUE(s.expect_and_keep_running("sc2.toml:")) << read_file(s.child.err_path);
    write(sc2, good_sc2);
    EXPECT_TRUE(s.expect_and_keep_running("hot reload: reloaded sc2.toml")) << read_file(s.child.err_path);

    // A broken shader: checked in the child compiler, reported with its line, the graph stays.
    const std::string frag = s.shaders + "/ssao/ssao.frag";
    const std::string good_frag = read_file(frag);
    write(frag, "#version 460\nlayout(location = 0) out float ao;\nvoid main() { ao = undefined_thing; }\n");
    EXPECT_TRUE(s.expect_and_keep_running("ssao.frag has errors")) << read_file(s.child.err_path);
    EXPECT_TRUE(std::regex_search(read_file(s.child.err_path), std::regex("ssao\\.frag:3: error")))
        << read_file(s.child.err_path);
    // Short malformed input, the kind glslang has crash reports on.
    write(frag, "#version 460\nvoid main( {");
    EXPECT_TRUE(s.expect_and_keep_running("ssao.frag:2")) << read_file(s.child.err_path);
    write(frag, good_frag);
    EXPECT_TRUE(s.expect_and_keep_running("hot reload: reloaded ssao.frag")) << read_file(s.child.err_path);

    const Exit e = s.stop();
    EXPECT_EQ(e.code, 128 + SIGTERM) << e.err; // stopped by the signal, between frames
    // Between frames, or by the one-second alarm when a rebuild was under way.
    EXPECT_TRUE(e.err.find("interrupted by signal 15") != std::string::npos ||
                e.err.find("still running a second after the signal") != std::string::npos)
        << e.err;
    EXPECT_EQ(e.err.find("validation messages"), std::string::npos) << e.err;
}

// A pass declared by its shader reloads with it: the shader is its declaration, so a parameter renamed
// in the shader is an error at the graph line that still sets the old name, the last good graph runs
// on, and the graph edited to match is picked up.
TEST(HotReload, AShaderDeclaredPassReloadsWithItsShader) {
    Session s;
    ASSERT_NO_FATAL_FAILURE(
        s.start("reload-fog", {"SHROUD_VALIDATION=1", std::string("SHROUD_SHADERC=") + SHROUD_SHADERC_PATH},
                "fog.toml"));
    const std::string frag = s.shaders + "/examples/fog.frag";
    const std::string good_frag = read_file(frag);
    std::string renamed = good_frag;
    for (size_t p = renamed.find("density"); p != std::string::npos; p = renamed.find("density", p))
        renamed.replace(p, 7, "thickness");
    write(frag, renamed);
    EXPECT_TRUE(s.expect_and_keep_running("keeps running")) << read_file(s.child.err_path);
    EXPECT_TRUE(
        std::regex_search(read_file(s.child.err_path),
                          std::regex("fog\\.toml:\\d+:\\d+: error: pass 'fog': pass type "
                                     "'fullscreen\\(examples/fog\\.frag\\)' has no parameter 'density'")))
        << read_file(s.child.err_path);
    const std::string graph = s.graphs + "/fog.toml";
    std::string edited = read_file(graph);
    edited.replace(edited.find("density ="), 9, "thickness =");
    write(graph, edited);
    EXPECT_TRUE(s.expect_and_keep_running("hot reload: reloaded fog.toml")) << read_file(s.child.err_path);
    const Exit e = s.stop();
    EXPECT_EQ(e.err.find("validation messages"), std::string::npos) << e.err;
}

// A scene pass added while the scene runs: the sun's shadow map written into the running graph file
// (shadows.toml's lines, no C++, no rebuild) is picked up; then an edit of the x-ray example's scene
// shader is checked against the graph like any shader-declared pass's, and the graph fixed after it
// reloads.
TEST(HotReload, AScenePassIsAddedAndReloadedWhileTheSceneRuns) {
    Session s;
    const std::string env_shaderc = std::string("SHROUD_SHADERC=") + SHROUD_SHADERC_PATH;
    ASSERT_NO_FATAL_FAILURE(s.start("reload-scene", {"SHROUD_VALIDATION=1", env_shaderc}, "xray.toml"));
    const std::string graph = s.graphs + "/xray.toml";
    const std::string shadows = read_file(s.graphs + "/shadows.toml");
    std::string with_shadows = read_file(graph);
    // shadows.toml's camera, map, pass and Phong binding, appended to the running x-ray graph.
    with_shadows += shadows.substr(shadows.find("[cameras.sun]"));
    with_shadows.erase(with_shadows.find("[views.shadow_map]"));
    write(graph, with_shadows);
    EXPECT_TRUE(s.expect_and_keep_running("hot reload: reloaded xray.toml")) << read_file(s.child.err_path);

    const std::string frag = s.shaders + "/examples/xray.frag";
    std::string renamed = read_file(frag);
    for (size_t p = renamed.find("strength"); p != std::string::npos; p = renamed.find("strength", p))
        renamed.replace(p, 8, "weight");
    write(frag, renamed);
    EXPECT_TRUE(s.expect_and_keep_running("keeps running")) << read_file(s.child.err_path);
    EXPECT_TRUE(std::regex_search(read_file(s.child.err_path),
                                  std::regex("xray\\.toml:\\d+:\\d+: error: pass 'xray': pass type "
                                             "'scene\\(ssao/scene\\.vert,examples/xray\\.frag\\)' has no "
                                             "parameter 'strength'")))
        << read_file(s.child.err_path);
    std::string fixed = read_file(graph);
    fixed.replace(fixed.find("strength ="), 10, "weight =");
    write(graph, fixed);
    const size_t reloads = count(read_file(s.child.err_path), "hot reload: reloaded xray.toml");
    EXPECT_TRUE(wait_for(
        s.child.err_path,
        [&](const std::string& text) { return count(text, "hot reload: reloaded xray.toml") > reloads; },
        std::chrono::seconds(30)))
        << read_file(s.child.err_path);
    const Exit e = s.stop();
    EXPECT_EQ(e.err.find("validation messages"), std::string::npos) << e.err;
}

// An edit that takes a shader past the device's limits (here 40 samplers, where lavapipe has 32 and
// crashed) is refused at the shader's line before any pipeline exists; the last good graph runs on.
TEST(HotReload, AShaderPastTheDeviceLimitsIsRefusedAndTheGraphRunsOn) {
    Session s;
    ASSERT_NO_FATAL_FAILURE(s.start("limits", {"SHROUD_VALIDATION=1"}, "fog.toml"));
    const std::string frag = s.shaders + "/examples/fog.frag";
    std::string text = read_file(frag);
    std::string samplers, sum;
    for (int i = 0; i < 40; ++i) {
        samplers += "layout(set = 0, binding = " + std::to_string(20 + i) + ") uniform sampler2D extra" +
                    std::to_string(i) + ";\n";
        sum += " + texture(extra" + std::to_string(i) + ", vec2(0.5)).r";
    }
    text.replace(text.find("void main()"), 0, samplers + "float extras() { return 0.0" + sum + "; }\n");
    text.replace(text.find("{", text.find("void main()")) + 1, 0, " float used_extras = extras();");
    write(frag, text);
    EXPECT_TRUE(s.expect_and_keep_running("samplers; the device allows")) << read_file(s.child.err_path);
    EXPECT_EQ(read_file(s.child.err_path).find("hot reload: reloaded"), std::string::npos)
        << read_file(s.child.err_path);
    const Exit e = s.stop();
    EXPECT_EQ(e.code, 128 + SIGTERM) << e.err;
    EXPECT_EQ(e.err.find("validation messages"), std::string::npos) << e.err;
}

// A stand-in for shroud-shaderc in a fresh folder: the real compiler until the file `marker` exists,
// then `misbehave` (a shell command). Every compile runs in the compiler child, so the program must
// start with a working one. Returns the stand-in's path.
std::string stand_in_compiler(const std::string& folder, const std::string& marker, const std::string& misbehave) {
    const std::string tools = temp_dir(folder);
    const std::string fake = tools + "/shroud-shaderc";
    std::ofstream(fake) << "#!/bin/sh\n[ -e '" << marker << "' ] && " << misbehave << "\nexec '" << SHROUD_SHADERC_PATH
                        << "' \"$@\"\n";
    fs::permissions(fake, fs::perms::owner_all);
    return fake;
}

// A shader compiler that crashes (as glslang can on malformed input) is reported; the program runs on.
TEST(HotReload, CrashingShaderCompilerDoesNotStopTheProgram) {
    const std::string marker = temp_dir("crash_marker") + "/crash-now";
    const std::string fake = stand_in_compiler("crashing_tool", marker, "kill -SEGV $$");
    Session s;
    ASSERT_NO_FATAL_FAILURE(s.start("crash", {"SHROUD_VALIDATION=0", "SHROUD_SHADERC=" + fake}));
    std::ofstream(marker) << "";
    const std::string frag = s.shaders + "/ssao/blur_packed.frag";
    write(frag, read_file(frag) + "\n// edited\n");
    EXPECT_TRUE(s.expect_and_keep_running("crashed the shader compiler")) << read_file(s.child.err_path);
    EXPECT_NE(read_file(s.child.err_path).find("signal 11"), std::string::npos)
        << read_file(s.child.err_path);
    const Exit e = s.stop();
    EXPECT_EQ(e.code, 128 + SIGTERM) << e.err; // stopped by the signal, between frames
    // Between frames, or by the one-second alarm when a rebuild was under way.
    EXPECT_TRUE(e.err.find("interrupted by signal 15") != std::string::npos ||
                e.err.find("still running a second after the signal") != std::string::npos)
        << e.err;
}

// A compile that never ends runs in the compiler child, off the frame loop: frames go on while it
// runs, and it is stopped at the time limit and reported as a time-out, not a crash.
TEST(HotReload, AHangingShaderCompileKeepsFramesGoingAndIsATimeOut) {
    const std::string marker = temp_dir("hang_marker") + "/hang-now";
    const std::string fake = stand_in_compiler("hanging_tool", marker, "exec sleep 600");
    Session s;
    ASSERT_NO_FATAL_FAILURE(
        s.start("hang", {"SHROUD_VALIDATION=0", "SHROUD_SHADERC=" + fake, "SHROUD_SHADER_TIME_LIMIT=4"}));
    std::ofstream(marker) << "";
    const std::string frag = s.shaders + "/ssao/blur_packed.frag";
    write(frag, read_file(frag) + "\n// edited\n");
    const std::string timed_out = "ran past its 4 s limit and was stopped";
    EXPECT_TRUE(s.expect_and_keep_running(timed_out)) << read_file(s.child.err_path);
    const std::string err = read_file(s.child.err_path);
    const size_t compiling = err.find("hot reload: compiling blur_packed.frag");
    const size_t stopped = err.find(timed_out);
    ASSERT_NE(compiling, std::string::npos) << err;
    ASSERT_NE(stopped, std::string::npos) << err;
    // 4 s of frames at 160x90 while the child hung (a line every 30 frames; about 12 lines in a
    // release build, fewer under ASan on a busy machine), where a blocking compile renders none.
    EXPECT_GE(count(err.substr(compiling, stopped - compiling), "shroud-rts: frame "), 1u) << err;
    EXPECT_EQ(err.find("crashed", compiling), std::string::npos) << err;
    const Exit e = s.stop();
    EXPECT_EQ(e.code, 128 + SIGTERM) << e.err;
}

} // namespace
} // namespace shroud::test
