#include "engine/reference/ReferenceAo.h"

#include "engine/platform/File.h"
#include "engine/scene/Random.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <thread>

#include <unistd.h>

namespace shroud::reference {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxBackFaces = 8; // back faces a reference ray may pass through before it gives up

// The closest hit of the ray o + t w, tnear < t < tfar; geomID is RTC_INVALID_GEOMETRY_ID on a miss.
RTCRayHit intersect(RTCScene rtc, RTCIntersectContext& ctx, glm::dvec3 o, glm::dvec3 w, float tnear,
                    float tfar) {
    RTCRayHit rh;
    rh.ray.org_x = float(o.x);
    rh.ray.org_y = float(o.y);
    rh.ray.org_z = float(o.z);
    rh.ray.dir_x = float(w.x);
    rh.ray.dir_y = float(w.y);
    rh.ray.dir_z = float(w.z);
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcInitIntersectContext(&ctx);
    rtcIntersect1(rtc, &ctx, &rh);
    return rh;
}

// A hit on a face whose geometry normal points along the ray (counter-clockwise = front, as Embree).
bool back_face(const RTCRayHit& rh, glm::dvec3 w) {
    return double(rh.hit.Ng_x) * w.x + double(rh.hit.Ng_y) * w.y + double(rh.hit.Ng_z) * w.z > 0.0;
}

// The scene's triangles, every instance's, camera-relative (in double, then float), as one Embree
// geometry; the scene committed.
RTCScene build_scene(RTCDevice device, const scene::SceneData& scene, glm::dvec3 camera_position) {
    RTCScene rtc = rtcNewScene(device);
    rtcSetSceneBuildQuality(rtc, RTC_BUILD_QUALITY_HIGH);

    // One triangle geometry with every instance's triangles, camera-relative, in double then float.
    size_t triangle_count = 0;
    for (const scene::Instance& inst : scene.instances)
        if (inst.mesh < scene.meshes.size()) triangle_count += scene.meshes[inst.mesh].index_count / 3;
    if (triangle_count > 0) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), triangle_count * 3));
        auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangle_count));
        size_t t = 0;
        for (const scene::Instance& inst : scene.instances) {
            if (inst.mesh >= scene.meshes.size()) continue;
            const scene::Mesh& m = scene.meshes[inst.mesh];
            glm::dmat4 model(inst.model);
            model[3] -= glm::dvec4(camera_position, 0.0);
            // A mirroring transform turns counter-clockwise (front) triangles clockwise (glTF 2.0,
            // "Meshes"): swap two corners so the geometry normal still leaves the front face.
            const bool mirrored = glm::determinant(glm::dmat3(model)) < 0.0;
            for (uint32_t k = 0; k + 2 < m.index_count; k += 3, ++t) {
                for (uint32_t c = 0; c < 3; ++c) {
                    const uint32_t corner = mirrored && c > 0 ? 3 - c : c;
                    const int64_t vi = int64_t(scene.indices[m.first_index + k + corner]) + m.vertex_offset;
                    glm::dvec3 p(0.0);
                    if (vi >= 0 && size_t(vi) < scene.vertices.size())
                        p = glm::dvec3(model *
                                       glm::dvec4(glm::dvec3(scene.vertices[size_t(vi)].position), 1.0));
                    vb[(t * 3 + c) * 3 + 0] = float(p.x);
                    vb[(t * 3 + c) * 3 + 1] = float(p.y);
                    vb[(t * 3 + c) * 3 + 2] = float(p.z);
                    ib[t * 3 + c] = uint32_t(t * 3 + c);
                }
            }
        }
        rtcCommitGeometry(geom);
        rtcAttachGeometry(rtc, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(rtc);
    return rtc;
}

// FNV-1a, 64 bits.
struct Hasher {
    uint64_t h = 0xcbf29ce484222325ull;
    void bytes(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    }
    template <class T>
    void value(const T& v) {
        bytes(&v, sizeof(T));
    }
};

// A cache entry: a header (magic, width, height, the key and an FNV-1a checksum of the values, each as
// two 32-bit halves), then width x height floats.
constexpr uint32_t kCacheMagic = 0x32415253u; // "SRA2"
constexpr size_t kCacheHeaderWords = 7;

uint64_t values_checksum(const std::vector<float>& ao) {
    Hasher h;
    h.bytes(ao.data(), ao.size() * sizeof(float));
    return h.h;
}

// Verified like the SPIR-V cache: a regular file of exactly the right size (a FIFO, a folder or a
// truncated file is a miss, never a wait or a short read), this key and size, the checksum, and every
// value a finite number in [0, 1]. Anything else is a miss, traced again and replaced.
bool read_cache_entry(const std::filesystem::path& file, uint64_t key, uint32_t width, uint32_t height,
                      std::vector<float>& ao) {
    const size_t n = size_t(width) * height;
    const size_t bytes = kCacheHeaderWords * 4 + n * sizeof(float);
    const platform::InputFile entry = platform::read_input_file(file, {.max_bytes = bytes});
    if (!entry.ok() || entry.bytes.size() != bytes) return false;
    uint32_t header[kCacheHeaderWords];
    std::memcpy(header, entry.bytes.data(), sizeof header);
    const auto join = [](uint32_t lo, uint32_t hi) { return uint64_t(lo) | uint64_t(hi) << 32; };
    if (header[0] != kCacheMagic || header[1] != width || header[2] != height || join(header[3], header[4]) != key)
        return false;
    ao.resize(n);
    std::memcpy(ao.data(), entry.bytes.data() + sizeof header, n * sizeof(float));
    if (values_checksum(ao) != join(header[5], header[6])) return false;
    return std::all_of(ao.begin(), ao.end(), [](float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; });
}

void write_cache_entry(const std::filesystem::path& file, uint64_t key, uint32_t width, uint32_t height,
                       const std::vector<float>& ao) {
    const uint64_t sum = values_checksum(ao);
    const uint32_t header[kCacheHeaderWords] = {kCacheMagic,       width,          height, uint32_t(key),
                                                uint32_t(key >> 32), uint32_t(sum), uint32_t(sum >> 32)};
    std::string bytes(sizeof header + ao.size() * sizeof(float), '\0');
    std::memcpy(bytes.data(), header, sizeof header);
    std::memcpy(bytes.data() + sizeof header, ao.data(), ao.size() * sizeof(float));
    platform::write_file_atomic(file.string(), bytes, nullptr);
}

bool check_gbuffer(const GBuffer& g, std::string* error) {
    const size_t n = size_t(g.width) * g.height;
    if (n == 0 || g.linear_depth.size() != n || g.normals.size() != 2 * n) {
        if (error) *error += "reference AO: the G-buffer's sizes do not match its width and height\n";
        return false;
    }
    return true;
}

// Orthonormal basis around a unit vector (Duff et al. 2017, "Building an orthonormal basis, revisited").
void basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
    const double s = n.z >= 0.0 ? 1.0 : -1.0;
    const double a = -1.0 / (s + n.z);
    const double c = n.x * n.y * a;
    t = {1.0 + s * n.x * n.x * a, s * c, -s * n.x};
    b = {c, s + n.y * n.y * a, -n.y};
}

// A bar redrawn in place on a terminal; in a log (stderr not a terminal), one line when the trace ends.
class Progress {
  public:
    Progress(bool on, uint32_t total) : on_(on), terminal_(isatty(fileno(stderr)) != 0), total_(total) {}
    void step() {
        const uint32_t done = ++done_;
        if (!on_) return;
        if (!terminal_) {
            if (done == total_) std::fprintf(stderr, "reference AO: %u rows traced\n", total_);
            return;
        }
        const uint32_t percent = uint32_t(uint64_t(done) * 100 / total_);
        std::lock_guard<std::mutex> lock(mutex_);
        if (percent / 5 == shown_ / 5 && done != total_) return;
        shown_ = percent;
        char bar[41];
        for (uint32_t i = 0; i < 40; ++i) bar[i] = i < percent * 40 / 100 ? '#' : '.';
        bar[40] = 0;
        std::fprintf(stderr, "\rreference AO [%s] %3u%%%s", bar, percent, done == total_ ? "\n" : "");
        std::fflush(stderr);
    }

  private:
    bool on_, terminal_;
    uint32_t total_;
    std::atomic<uint32_t> done_{0};
    std::mutex mutex_;
    uint32_t shown_ = 1000;
};

} // namespace

double reference_falloff(double x) {
    return x >= 1.0 ? 0.0 : x <= 0.0 ? 1.0 : 1.0 - x * x;
}

glm::dvec3 oct_decode(float x, float y) {
    glm::dvec3 n(x, y, 1.0 - std::abs(double(x)) - std::abs(double(y)));
    if (n.z < 0.0) {
        const double nx = n.x, ny = n.y;
        n.x = (1.0 - std::abs(ny)) * (nx >= 0.0 ? 1.0 : -1.0);
        n.y = (1.0 - std::abs(nx)) * (ny >= 0.0 ? 1.0 : -1.0);
    }
    const double len = glm::length(n);
    return len > 0.0 && std::isfinite(len) ? n / len : glm::dvec3(0, 0, 1);
}

std::vector<float> compute_reference_ao(const scene::SceneData& scene, const ViewInfo& view, const GBuffer& g,
                                        const ReferenceParams& params, std::string* error) {
    if (!check_gbuffer(g, error)) return {};
    if (!(params.radius > 0.0f) || params.rays == 0) {
        if (error) *error += "reference AO: radius and rays must be positive\n";
        return {};
    }
    RTCDevice device = rtcNewDevice("threads=1");
    if (!device) {
        if (error) *error += "reference AO: rtcNewDevice failed\n";
        return {};
    }
    RTCScene rtc = build_scene(device, scene, view.camera_position);

    // View space -> camera-relative world space: the inverse of FrameData::view, in double.
    const glm::dmat4 inv_view = glm::inverse(glm::dmat4(view.view));
    const glm::dmat3 inv_rot(inv_view);
    const uint32_t k = uint32_t(std::ceil(std::sqrt(double(params.rays))));
    const uint32_t n_rays = k * k;
    const double R = params.radius;
    std::vector<float> ao(size_t(g.width) * g.height, 1.0f);
    std::atomic<uint32_t> next_row{0};
    Progress progress(params.progress, g.height);

    const auto worker = [&]() {
        RTCIntersectContext ctx;
        for (;;) {
            const uint32_t y = next_row++;
            if (y >= g.height) break;
            for (uint32_t x = 0; x < g.width; ++x) {
                const size_t i = size_t(y) * g.width + x;
                const double d = g.linear_depth[i];
                if (!(d > 0.0) || !std::isfinite(d)) continue;
                const double u = (double(x) + 0.5) / double(g.width),
                             v = (double(y) + 0.5) / double(g.height);
                const glm::dvec3 pv((u * 2.0 - 1.0) * double(view.proj_scale.x) * d,
                                    (v * 2.0 - 1.0) * double(view.proj_scale.y) * d, -d);
                const glm::dvec3 p = glm::dvec3(inv_view * glm::dvec4(pv, 1.0));
                glm::dvec3 n = inv_rot * oct_decode(g.normals[2 * i], g.normals[2 * i + 1]);
                n = glm::normalize(n);
                glm::dvec3 tx, ty;
                basis(n, tx, ty);
                const double eps = 1e-4 + 2e-4 * d;
                const glm::dvec3 o = p + n * eps;
                // Is the origin inside a closed mesh? (The G-buffer point of a face seen almost
                // edge-on, or of a sub-pixel pole, can be rebuilt a hair inside the object.) Then the
                // ray straight into the surface meets a back face first, and the hemisphere's rays
                // pass through back faces to the first front face. Elsewhere every face occludes,
                // so one-sided geometry (a ceiling quad seen from below) still counts.
                const RTCRayHit into =
                    intersect(rtc, ctx, o, -n, 0.0f, std::numeric_limits<float>::infinity());
                const bool inside = into.hit.geomID != RTC_INVALID_GEOMETRY_ID && back_face(into, -n);
                Random rng{mix64(uint64_t(params.seed) * 0x9e3779b97f4a7c15ull + i)};
                double occlusion = 0.0;
                for (uint32_t sy = 0; sy < k; ++sy)
                    for (uint32_t sx = 0; sx < k; ++sx) {
                        // Stratified (jittered) over the unit square, mapped cosine-weighted (Malley).
                        const double u1 = (double(sy) + rng.uniform_double()) / double(k);
                        const double u2 = (double(sx) + rng.uniform_double()) / double(k);
                        const double r = std::sqrt(u1), phi = 2.0 * kPi * u2;
                        const glm::dvec3 w = tx * (r * std::cos(phi)) + ty * (r * std::sin(phi)) +
                                             n * std::sqrt(std::max(0.0, 1.0 - u1));
                        float tnear = 0.0f;
                        for (int pass = 0; pass < (inside ? kMaxBackFaces : 1); ++pass) {
                            const RTCRayHit rh = intersect(rtc, ctx, o, w, tnear, float(R));
                            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
                            if (!inside || !back_face(rh, w)) {
                                occlusion += reference_falloff(rh.ray.tfar / R);
                                break;
                            }
                            tnear = std::nextafter(rh.ray.tfar, float(R)) + float(eps) * 0.01f;
                        }
                    }
                ao[i] = float(1.0 - occlusion / double(n_rays));
            }
            progress.step();
        }
    };
    uint32_t threads = params.threads ? params.threads : std::max(1u, std::thread::hardware_concurrency());
    threads = std::min(threads, std::max(1u, g.height));
    std::vector<std::thread> pool;
    for (uint32_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();

    rtcReleaseScene(rtc);
    rtcReleaseDevice(device);
    return ao;
}

std::vector<std::vector<float>> trace_depth_layers(const scene::SceneData& scene, const ViewInfo& view,
                                                   uint32_t width, uint32_t height, uint32_t count,
                                                   std::string* error) {
    std::vector<std::vector<float>> layers(count, std::vector<float>(size_t(width) * height, 0.0f));
    RTCDevice device = rtcNewDevice("threads=1");
    if (!device) {
        if (error) *error += "depth layers: rtcNewDevice failed\n";
        return {};
    }
    RTCScene rtc = build_scene(device, scene, view.camera_position);
    const glm::dmat3 inv_rot(glm::inverse(glm::dmat4(view.view)));
    RTCIntersectContext ctx;
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            const double u = (double(x) + 0.5) / double(width), v = (double(y) + 0.5) / double(height);
            // The view ray whose parameter is the linear depth (its view-space z is -1).
            const glm::dvec3 w = inv_rot * glm::dvec3((u * 2.0 - 1.0) * double(view.proj_scale.x),
                                                      (v * 2.0 - 1.0) * double(view.proj_scale.y), -1.0);
            float tnear = 0.0f;
            uint32_t layer = 0; // the next layer wanted: even a front face, odd a back face (0: any face)
            for (int hit = 0; hit < 64 && layer < count; ++hit) {
                const RTCRayHit rh =
                    intersect(rtc, ctx, glm::dvec3(0.0), w, tnear, std::numeric_limits<float>::infinity());
                if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
                if (layer == 0 || back_face(rh, w) == (layer % 2 == 1))
                    layers[layer++][size_t(y) * width + x] = rh.ray.tfar;
                tnear = std::nextafter(rh.ray.tfar, std::numeric_limits<float>::infinity()) * (1.0f + 1e-6f);
            }
        }
    rtcReleaseScene(rtc);
    rtcReleaseDevice(device);
    return layers;
}

std::string_view tracer_source_sha256() {
    return SHROUD_TRACER_SHA256;
}

uint64_t reference_key(const scene::SceneData& scene, const ViewInfo& view, const GBuffer& g,
                       const ReferenceParams& params, std::string_view tracer) {
    Hasher h;
    h.bytes(tracer.data(), tracer.size());
    for (const scene::Vertex& v : scene.vertices) h.value(v.position);
    h.bytes(scene.indices.data(), scene.indices.size() * sizeof(uint32_t));
    for (const scene::Mesh& m : scene.meshes) {
        h.value(m.first_index);
        h.value(m.index_count);
        h.value(m.vertex_offset);
    }
    for (const scene::Instance& i : scene.instances) {
        h.value(i.mesh);
        h.value(i.model);
    }
    h.value(view.view);
    h.value(view.proj_scale);
    h.value(view.camera_position);
    h.value(g.width);
    h.value(g.height);
    h.bytes(g.linear_depth.data(), g.linear_depth.size() * sizeof(float));
    h.bytes(g.normals.data(), g.normals.size() * sizeof(float));
    h.value(params.radius);
    h.value(params.rays);
    h.value(params.seed);
    return h.h;
}

std::string default_cache_dir(const std::string& fallback) {
    if (const char* e = std::getenv("SHROUD_REFERENCE_CACHE"); e && *e) return e;
    if (const char* e = std::getenv("XDG_CACHE_HOME"); e && *e) return std::string(e) + "/shroud/reference";
    if (const char* e = std::getenv("HOME"); e && *e) return std::string(e) + "/.cache/shroud/reference";
    return fallback;
}

std::vector<float> cached_reference_ao(const scene::SceneData& scene, const ViewInfo& view, const GBuffer& g,
                                       const ReferenceParams& params, const std::string& cache_dir,
                                       std::string* error, bool* from_cache) {
    namespace fs = std::filesystem;
    if (from_cache) *from_cache = false;
    if (!check_gbuffer(g, error)) return {};
    fs::path file;
    const uint64_t key = reference_key(scene, view, g, params);
    if (!cache_dir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "%016llx.ao", static_cast<unsigned long long>(key));
        file = fs::path(cache_dir) / name;
        std::vector<float> ao;
        if (read_cache_entry(file, key, g.width, g.height, ao)) {
            if (from_cache) *from_cache = true;
            return ao;
        }
    }
    std::vector<float> ao = compute_reference_ao(scene, view, g, params, error);
    if (ao.empty() || file.empty()) return ao;
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    // Replaces a bad entry too; a failed write removes its temporary file (an unwritable cache is not
    // an error: the image was traced).
    write_cache_entry(file, key, g.width, g.height, ao);
    return ao;
}

} // namespace shroud::reference
