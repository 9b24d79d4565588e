#include "lanemap/localizer/ridge_engine.hpp"

#include "lanemap/localizer/birdseye.hpp"
#include "lanemap/map/error.hpp"

#include "cpu_vector.hpp"

#if defined(LANEMAP_HAVE_CUDA)
#include "ridge_cuda.hpp"
#endif

namespace lanemap::loc {
namespace {

class CpuEngine : public RidgeEngine {
public:
    std::string name() const override { return "cpu"; }
    void detect_levels(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels,
                       std::vector<RidgePoint>& out) override {
        cpu_detect_levels(img, valid, params, levels, ws_, out);
    }
    void warp_detect_levels(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                            const BirdsEyeSpec& spec, const ridge::Params& params, int levels, BirdsEye& birdseye,
                            std::vector<RidgePoint>& out) override {
        warp_birdseye(bgr, width, height, stride, warp, spec, birdseye);
        cpu_detect_levels(birdseye.grey.view(), birdseye.valid.data(), params, levels, ws_, out);
    }

private:
    RidgeWorkspace ws_;
};

#if defined(LANEMAP_HAVE_CUDA)
// The GPU does the pixel work; the points are finished here with the CPU's own functions.
class CudaEngine : public RidgeEngine {
public:
    std::string name() const override { return gpu_.name(); }
    void detect_levels(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels,
                       std::vector<RidgePoint>& out) override {
        raw_.clear();
        gpu_.detect_levels(img.data, img.width, img.height, img.stride, valid, params, levels, raw_);
        convert(out);
    }
    void warp_detect_levels(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                            const BirdsEyeSpec& spec, const ridge::Params& params, int levels, BirdsEye& birdseye,
                            std::vector<RidgePoint>& out) override {
        ridge::WarpParams wp = warp;
        wp.src_width = width, wp.src_height = height;
        const ridge::Band band = warp_band(wp, spec.width(), spec.height(), height);
        birdseye.grey = GreyImage();
        birdseye.valid.clear();
        raw_.clear();
        gpu_.warp_detect_levels(bgr, width, height, stride, wp, band, spec.width(), spec.height(), params, levels, raw_);
        convert(out);
    }

private:
    void convert(std::vector<RidgePoint>& out) {
        std::size_t i = 0;
        while (i < raw_.size()) {
            const int level = raw_[i].level;
            const std::size_t first = out.size();
            for (; i < raw_.size() && raw_[i].level == level; ++i) {
                const auto& r = raw_[i];
                out.push_back(make_point(r.x, r.y, r.nx, r.ny, r.t, r.strength, r.ratio));
                set_flanks(out.back(), r.centre, r.minus, r.plus);
            }
            to_input_pixels(out, first, level);
        }
    }

    cuda::RidgeGpu gpu_;
    std::vector<cuda::RawPoint> raw_;
};
#endif

} // namespace

namespace {
bool cpu_has_avx2() {
#if LANEMAP_HAVE_AVX2_PATH
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}
bool g_vector = cpu_has_avx2();
} // namespace

bool vector_path::avx2() { return g_vector; }

bool cpu_vector_available() { return cpu_has_avx2(); }

void set_cpu_vector(bool enabled) { g_vector = enabled && cpu_has_avx2(); }

Device parse_device(const std::string& name) {
    if (name == "cpu") return Device::cpu;
    if (name == "cuda") return Device::cuda;
    if (name == "auto") return Device::automatic;
    throw InputError("--device '" + name + "' is not cpu, cuda or auto");
}

bool cuda_available(std::string* why) {
#if defined(LANEMAP_HAVE_CUDA)
    return cuda::device_available(why);
#else
    if (why) *why = "lanemap was built without CUDA (no nvcc found, or LANEMAP_CUDA=OFF)";
    return false;
#endif
}

void require_device(Device device) {
    std::string why;
    if (device == Device::cuda && !cuda_available(&why)) throw InputError("--device cuda: " + why);
}

std::unique_ptr<RidgeEngine> make_engine(Device device) {
    if (device == Device::cpu) return std::make_unique<CpuEngine>();
    require_device(device);
    if (device == Device::automatic && !cuda_available()) return std::make_unique<CpuEngine>();
#if defined(LANEMAP_HAVE_CUDA)
    try {
        return std::make_unique<CudaEngine>();
    } catch (const std::runtime_error& e) {
        if (device == Device::automatic) return std::make_unique<CpuEngine>();
        throw InputError(std::string("--device cuda: ") + e.what());
    }
#else
    return std::make_unique<CpuEngine>();
#endif
}

} // namespace lanemap::loc
