#include "engine/reference/Metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace shroud::reference {
namespace {

// Separable Gaussian convolution of a W x H image, clamped to the image (taps outside get no weight).
std::vector<double> blur(const std::vector<double>& in, uint32_t W, uint32_t H,
                         const std::vector<double>& kernel) {
    const int r = int(kernel.size() / 2);
    std::vector<double> tmp(in.size(), 0.0), out(in.size(), 0.0);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            double s = 0;
            for (int k = -r; k <= r; ++k) {
                const int xx = int(x) + k;
                if (xx >= 0 && xx < int(W)) s += kernel[size_t(k + r)] * in[size_t(y) * W + size_t(xx)];
            }
            tmp[size_t(y) * W + x] = s;
        }
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            double s = 0;
            for (int k = -r; k <= r; ++k) {
                const int yy = int(y) + k;
                if (yy >= 0 && yy < int(H)) s += kernel[size_t(k + r)] * tmp[size_t(yy) * W + x];
            }
            out[size_t(y) * W + x] = s;
        }
    return out;
}

} // namespace

std::vector<float> upsample_nearest(std::span<const float> image, uint32_t w, uint32_t h, uint32_t W,
                                    uint32_t H) {
    assert(image.size() == size_t(w) * h);
    std::vector<float> out(size_t(W) * H);
    for (uint32_t y = 0; y < H; ++y) {
        const uint32_t sy = std::min(uint32_t(uint64_t(y) * h / H), h - 1);
        for (uint32_t x = 0; x < W; ++x) {
            const uint32_t sx = std::min(uint32_t(uint64_t(x) * w / W), w - 1);
            out[size_t(y) * W + x] = image[size_t(sy) * w + sx];
        }
    }
    return out;
}

std::vector<uint8_t> depth_edge_mask(std::span<const float> depth, uint32_t W, uint32_t H,
                                     const MetricsOptions& o) {
    std::vector<uint8_t> seed(size_t(W) * H, 0);
    const auto at = [&](int x, int y) { return depth[size_t(y) * W + size_t(x)]; };
    for (int y = 0; y < int(H); ++y)
        for (int x = 0; x < int(W); ++x) {
            const float d = at(x, y);
            if (!(d > 0.0f)) continue;
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= int(W) || ny[k] >= int(H)) continue;
                const float dn = at(nx[k], ny[k]);
                if (!(std::abs(dn - d) <= o.edge_ratio * d)) seed[size_t(y) * W + size_t(x)] = 1;
            }
        }
    // Dilate by edge_band (a square), separably; keep geometry pixels.
    const int b = int(o.edge_band);
    std::vector<uint8_t> rows(seed.size(), 0), mask(seed.size(), 0);
    for (int y = 0; y < int(H); ++y)
        for (int x = 0; x < int(W); ++x) {
            uint8_t m = 0;
            for (int k = std::max(0, x - b); k <= std::min(int(W) - 1, x + b) && !m; ++k)
                m = seed[size_t(y) * W + size_t(k)];
            rows[size_t(y) * W + size_t(x)] = m;
        }
    for (int y = 0; y < int(H); ++y)
        for (int x = 0; x < int(W); ++x) {
            if (!(at(x, y) > 0.0f)) continue;
            uint8_t m = 0;
            for (int k = std::max(0, y - b); k <= std::min(int(H) - 1, y + b) && !m; ++k)
                m = rows[size_t(k) * W + size_t(x)];
            mask[size_t(y) * W + size_t(x)] = m;
        }
    return mask;
}

double masked_ssim(std::span<const float> a, std::span<const float> b, std::span<const uint8_t> mask,
                   uint32_t W, uint32_t H, uint32_t window) {
    const size_t n = size_t(W) * H;
    const int r = int(window / 2);
    std::vector<double> kernel(size_t(2 * r + 1));
    for (int k = -r; k <= r; ++k) kernel[size_t(k + r)] = std::exp(-double(k * k) / (2.0 * 1.5 * 1.5));
    std::vector<double> m(n), ma(n), mb(n), maa(n), mbb(n), mab(n);
    for (size_t i = 0; i < n; ++i) {
        const double w = mask[i] ? 1.0 : 0.0;
        const double x = std::isfinite(a[i]) ? a[i] : 0.0, y = std::isfinite(b[i]) ? b[i] : 0.0;
        m[i] = w, ma[i] = w * x, mb[i] = w * y, maa[i] = w * x * x, mbb[i] = w * y * y, mab[i] = w * x * y;
    }
    const auto M = blur(m, W, H, kernel), A = blur(ma, W, H, kernel), B = blur(mb, W, H, kernel);
    const auto AA = blur(maa, W, H, kernel), BB = blur(mbb, W, H, kernel), AB = blur(mab, W, H, kernel);
    constexpr double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
    double sum = 0;
    uint64_t count = 0;
    for (size_t i = 0; i < n; ++i) {
        if (!mask[i] || !(M[i] > 0)) continue;
        const double mu_a = A[i] / M[i], mu_b = B[i] / M[i];
        const double va = std::max(0.0, AA[i] / M[i] - mu_a * mu_a),
                     vb = std::max(0.0, BB[i] / M[i] - mu_b * mu_b);
        const double cov = AB[i] / M[i] - mu_a * mu_b;
        sum +=
            ((2 * mu_a * mu_b + C1) * (2 * cov + C2)) / ((mu_a * mu_a + mu_b * mu_b + C1) * (va + vb + C2));
        ++count;
    }
    return count ? sum / double(count) : 1.0;
}

AoMetrics compute_metrics(std::span<const float> ao, uint32_t aw, uint32_t ah,
                          std::span<const float> reference, std::span<const float> depth, uint32_t W,
                          uint32_t H, const MetricsOptions& o) {
    AoMetrics m;
    for (float v : ao) {
        if (std::isnan(v))
            ++m.nan_count;
        else if (std::isinf(v))
            ++m.inf_count;
    }
    const std::vector<float> full = upsample_nearest(ao, aw, ah, W, H);
    const std::vector<uint8_t> edge = depth_edge_mask(depth, W, H, o);
    std::vector<uint8_t> geometry(size_t(W) * H, 0);
    std::vector<double> errors;
    double se = 0, ae = 0, se_edge = 0, se_border = 0, se_interior = 0, sum = 0, sum_ref = 0;
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            if (!(depth[i] > 0.0f)) continue;
            geometry[i] = 1;
            const double v = full[i];
            const double e = std::isfinite(v) ? std::abs(v - double(reference[i])) : 1.0;
            errors.push_back(e);
            se += e * e, ae += e, sum += std::isfinite(v) ? v : 0.0, sum_ref += reference[i];
            const bool border =
                x < o.border_band || y < o.border_band || x + o.border_band >= W || y + o.border_band >= H;
            if (edge[i]) se_edge += e * e, ++m.edge_pixels;
            if (border) se_border += e * e, ++m.border_pixels;
            if (!edge[i] && !border) se_interior += e * e, ++m.interior_pixels;
        }
    m.pixels = errors.size();
    if (m.pixels == 0) return m;
    const double n = double(m.pixels);
    m.rmse = std::sqrt(se / n);
    m.mae = ae / n;
    m.mean = sum / n;
    m.mean_reference = sum_ref / n;
    const size_t k = std::min(errors.size() - 1, size_t(std::ceil(0.99 * n)) - 1);
    std::nth_element(errors.begin(), errors.begin() + std::ptrdiff_t(k), errors.end());
    m.p99 = errors[k];
    m.rmse_edge = m.edge_pixels ? std::sqrt(se_edge / double(m.edge_pixels)) : 0.0;
    m.rmse_border = m.border_pixels ? std::sqrt(se_border / double(m.border_pixels)) : 0.0;
    m.rmse_interior = m.interior_pixels ? std::sqrt(se_interior / double(m.interior_pixels)) : 0.0;
    m.ssim = masked_ssim(full, reference, geometry, W, H, o.ssim_window);
    return m;
}

} // namespace shroud::reference
