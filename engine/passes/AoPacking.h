// The CPU side of the packed AO texel (shaders/shared/ao_packing.glsl): what read-back code needs to
// turn an image of packed texels into AO.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace shroud::passes {

// `texels` holds packed RGBA texels (4 floats each); afterwards it holds their AO, one float a texel
// (packed_ao() in the shader). A texel with any non-finite channel becomes NaN, so that a pass that
// wrote garbage cannot read back as plausible occlusion.
inline void unpack_ao_texels(std::vector<float>& texels) {
    const size_t n = texels.size() / 4;
    for (size_t i = 0; i < n; ++i) {
        const float* t = &texels[4 * i];
        const bool finite =
            std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2]) && std::isfinite(t[3]);
        texels[i] = finite ? std::fabs(t[0]) - 1.0f : NAN;
    }
    texels.resize(n);
}

} // namespace shroud::passes
