#include "lanemap/localizer/birdseye.hpp"

namespace lanemap::loc {

void warp_birdseye(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                   const BirdsEyeSpec& spec, BirdsEye& out) {
    const int w = spec.width(), h = spec.height();
    if (out.grey.width != w || out.grey.height != h) {
        out.grey = GreyImage(w, h);
        out.valid.assign(static_cast<std::size_t>(w) * h, 0);
    }
    ridge::WarpParams wp = warp;
    wp.src_width = width, wp.src_height = height;
    for (int r = 0; r < h; ++r) {
        std::uint8_t* g = out.grey.pixels.data() + static_cast<std::size_t>(r) * w;
        std::uint8_t* v = out.valid.data() + static_cast<std::size_t>(r) * w;
        for (int c = 0; c < w; ++c) {
            float u, vv;
            if (ridge::ground_to_image(wp, static_cast<float>(c), static_cast<float>(r), &u, &vv)) {
                g[c] = static_cast<std::uint8_t>(ridge::sample_grey(bgr, width, height, stride, u, vv) + 0.5f);
                v[c] = 1;
            } else {
                g[c] = 0;
                v[c] = 0;
            }
        }
    }
}

GreyImage to_grey(const std::uint8_t* bgr, int width, int height, int stride) {
    GreyImage out(width, height);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* p = bgr + static_cast<long>(y) * stride;
        std::uint8_t* o = out.pixels.data() + static_cast<std::size_t>(y) * width;
        for (int x = 0; x < width; ++x) o[x] = static_cast<std::uint8_t>((p[3 * x] + 2 * p[3 * x + 1] + p[3 * x + 2] + 2) / 4);
    }
    return out;
}

} // namespace lanemap::loc
