// Error of an AO image against a reference, over the pixels that show geometry (linear depth > 0).
// Pure CPU. Definitions: docs/AOBENCH.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace shroud::reference {

struct MetricsOptions {
    uint32_t edge_band = 4;    // pixels within this many (Chebyshev) of a depth discontinuity
    float edge_ratio = 0.1f;   // a discontinuity: a 4-neighbour whose depth differs by more than this
                               // fraction of the pixel's own depth (sky neighbours count)
    uint32_t border_band = 8;  // pixels within this many of the screen border
    uint32_t ssim_window = 11; // Gaussian window side (odd), sigma 1.5 as Wang et al. 2004
};

struct AoMetrics {
    uint64_t pixels = 0; // geometry pixels compared
    double rmse = 0, mae = 0, p99 = 0, ssim = 1;
    double mean = 0, mean_reference = 0; // mean AO of the image and of the reference
    double rmse_edge = 0;                // over geometry pixels in the depth-edge band
    uint64_t edge_pixels = 0;
    double rmse_border = 0; // over geometry pixels in the screen-border band
    uint64_t border_pixels = 0;
    double rmse_interior = 0; // over geometry pixels in neither band
    uint64_t interior_pixels = 0;
    uint64_t nan_count = 0, inf_count = 0; // over every texel of the AO image, at its own size
};

// Nearest-neighbour upsampling of a w x h image to W x H (full-resolution pixel x reads x * w / W).
std::vector<float> upsample_nearest(std::span<const float> image, uint32_t w, uint32_t h, uint32_t W,
                                    uint32_t H);

// 1 where a geometry pixel lies within options.edge_band of a depth discontinuity.
std::vector<uint8_t> depth_edge_mask(std::span<const float> depth, uint32_t W, uint32_t H,
                                     const MetricsOptions& options = {});

// `ao` is aw x ah (any size; upsampled nearest to W x H); `reference` and `depth` are W x H.
// Non-finite AO pixels count as an error of 1 (and are counted in nan_count / inf_count).
AoMetrics compute_metrics(std::span<const float> ao, uint32_t aw, uint32_t ah,
                          std::span<const float> reference, std::span<const float> depth, uint32_t W,
                          uint32_t H, const MetricsOptions& options = {});

// Masked SSIM (Wang et al. 2004; C1 = 0.01^2, C2 = 0.03^2 for a range of 1) with a Gaussian window,
// statistics taken over mask pixels only, averaged over mask pixels. 1 when the mask is empty.
double masked_ssim(std::span<const float> a, std::span<const float> b, std::span<const uint8_t> mask,
                   uint32_t W, uint32_t H, uint32_t window = 11);

} // namespace shroud::reference
