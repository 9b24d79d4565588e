#pragma once
// One interface, two implementations of the detector's pixel work: the CPU (src/ridge/ridge_cpu.cpp,
// src/birdseye.cpp) and CUDA (src/ridge/ridge_cuda.cu, built when nvcc is found); the dispatcher is
// src/ridge/ridge_dispatch.cpp. Both run the cascade of every pyramid level and return the raw level points in
// the same order (level, then row, then column); merging across levels and chains happen once, on the
// host, for both.
#include "lanemap/localizer/birdseye.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/ridge.hpp"

#include <memory>
#include <string>
#include <vector>

namespace lanemap::loc {

enum class Device { cpu, cuda, automatic };

/// "cpu" | "cuda" | "auto"; InputError otherwise.
Device parse_device(const std::string& name);

class RidgeEngine {
public:
    virtual ~RidgeEngine() = default;
    /// "cpu" or "cuda:N (GPU name)".
    virtual std::string name() const = 0;
    /// The cascade on every level of a grey image (valid: optional convex mask), points in pixels of
    /// the input, appended to `out`.
    virtual void detect_levels(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels,
                               std::vector<RidgePoint>& out) = 0;
    /// Warp a BGR frame onto the bird's-eye grid and run the cascade on it. `birdseye` receives the
    /// grid where the engine has it on the host (the CPU); the CUDA engine leaves it empty.
    virtual void warp_detect_levels(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                                    const BirdsEyeSpec& spec, const ridge::Params& params, int levels, BirdsEye& birdseye,
                                    std::vector<RidgePoint>& out) = 0;
};

/// The engine for a device. `cuda` throws InputError when lanemap was built without CUDA or no GPU is
/// present; `automatic` takes the GPU when there is one.
std::unique_ptr<RidgeEngine> make_engine(Device device);

/// The one check of a requested device, for a command's setup (before it touches any output) and
/// make_engine alike: InputError "--device cuda: WHY" when cuda is asked for and cannot be had.
void require_device(Device device);

/// Whether a CUDA engine can be made; when not, `why` says why.
bool cuda_available(std::string* why = nullptr);

/// Whether this CPU can take the CPU engine's AVX2 loops (x86-64 with AVX2).
bool cpu_vector_available();

/// Turn the CPU engine's AVX2 loops on (the default, where available) or off. Results are the same
/// either way (tests/unit/test_device_parity.cpp checks it); tests and benchmarks compare the two.
/// Process-wide; not to be called while a detector runs.
void set_cpu_vector(bool enabled);

/// The CPU engine's level loop, shared by detect_ridges.
void cpu_detect_levels(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels, RidgeWorkspace& ws,
                       std::vector<RidgePoint>& out);

} // namespace lanemap::loc
