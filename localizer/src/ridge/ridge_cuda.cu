// CUDA kernels of the ridge detector. Every formula comes from ridge_impl.hpp (the candidate test,
// the 5x5 pass and the pyramid step are the CPU's own functions); this file only maps pixels to threads. Built with --fmad=false so that no multiply-add is fused differently from the
// CPU: the two paths then compute bit-identical floats.
#include "ridge_cuda.hpp"
#include "ridge_impl.hpp"

#include "lanemap/map/error.hpp"

#include <cuda_runtime.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace lanemap::loc::cuda {
namespace {

using namespace lanemap::loc::ridge;

void check(cudaError_t e, const char* what) {
    if (e != cudaSuccess) throw DeviceError(std::string("CUDA: ") + what + ": " + cudaGetErrorString(e));
}

constexpr int kMaxLevels = 5;

__global__ void grey_kernel(const std::uint8_t* bgr, int width, int stride, int vmin, int vmax, std::uint8_t* grey) {
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = vmin + blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= width || y > vmax) return;
    grey[static_cast<long>(y) * width + x] = static_cast<std::uint8_t>(paint_grey(bgr + static_cast<long>(y) * stride + 3 * x));
}

__global__ void warp_kernel(const std::uint8_t* src, int width, WarpParams wp, Band band, int gw, int gh, std::uint8_t* out,
                            std::uint8_t* valid) {
    const int c = blockIdx.x * blockDim.x + threadIdx.x, r = blockIdx.y * blockDim.y + threadIdx.y;
    if (c >= gw || r >= gh) return;
    float u = 0, v = 0;
    const bool seen = warp_coord(wp, c, r, &u, &v) && sample_seen(u, v, width, band);
    const long i = static_cast<long>(r) * gw + c;
    valid[i] = seen;
    out[i] = seen ? sample_fixed(src, width, fixed_coord(u), fixed_coord(v)) : 0;
}

__global__ void ratio_kernel(const std::uint8_t* img, int w, int h, float min_lap, float min_ratio, float floor_, float* ratio) {
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x >= w || y >= h) return;
    const bool inside = x >= 2 && x < w - 2 && y >= 2 && y < h - 2;
    ratio[static_cast<long>(y) * w + x] = inside ? ratio_at(img, w, x, y, min_lap, min_ratio, floor_) : 0.0f;
}

__global__ void candidate_kernel(const std::uint8_t* img, const std::uint8_t* valid, const float* ratio, int w, int h, Params p,
                                 int level, RawPoint* out, unsigned* count, unsigned capacity) {
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x < 5 || y < 5 || x >= w - 5 || y >= h - 5) return;
    Candidate c;
    if (!candidate_at(img, w, valid, ratio, w, x, y, p, &c)) return;
    const unsigned i = atomicAdd(count, 1u);
    if (i < capacity) out[i] = RawPoint{x, y, level, c.nx, c.ny, c.t, c.strength, c.ratio, c.centre, c.minus, c.plus};
}

__global__ void downsample_kernel(const std::uint8_t* in, int w_in, int w, int h, std::uint8_t* out) {
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x < w && y < h) out[static_cast<long>(y) * w + x] = downsample_at(in, w_in, x, y);
}

__global__ void downsample_mask_kernel(const std::uint8_t* in, int w_in, int w, int h, std::uint8_t* out) {
    const int x = blockIdx.x * blockDim.x + threadIdx.x, y = blockIdx.y * blockDim.y + threadIdx.y;
    if (x < w && y < h) out[static_cast<long>(y) * w + x] = downsample_mask_at(in, w_in, x, y);
}

// A device buffer that only grows.
template <typename T>
struct DeviceBuffer {
    T* ptr = nullptr;
    std::size_t size = 0;
    void reserve(std::size_t n) {
        if (n <= size) return;
        if (ptr) cudaFree(ptr);
        check(cudaMalloc(&ptr, n * sizeof(T)), "cudaMalloc");
        size = n;
    }
    ~DeviceBuffer() {
        if (ptr) cudaFree(ptr);
    }
};

template <typename T>
struct PinnedBuffer {
    T* ptr = nullptr;
    std::size_t size = 0;
    void reserve(std::size_t n) {
        if (n <= size) return;
        if (ptr) cudaFreeHost(ptr);
        check(cudaMallocHost(&ptr, n * sizeof(T)), "cudaMallocHost");
        size = n;
    }
    ~PinnedBuffer() {
        if (ptr) cudaFreeHost(ptr);
    }
};

dim3 grid_for(int w, int h, dim3 block) { return dim3((w + block.x - 1) / block.x, (h + block.y - 1) / block.y); }

} // namespace

bool device_available(std::string* why) {
    int n = 0;
    const cudaError_t e = cudaGetDeviceCount(&n);
    if (e != cudaSuccess || n == 0) {
        if (why) *why = e != cudaSuccess ? std::string("no usable CUDA device (") + cudaGetErrorString(e) + ")" : "no CUDA device present";
        cudaGetLastError(); // clear the sticky error for later calls
        return false;
    }
    return true;
}

struct RidgeGpu::Impl {
    cudaStream_t stream = nullptr;
    int device = 0;
    std::string name;
    PinnedBuffer<std::uint8_t> host_in;
    PinnedBuffer<RawPoint> host_points;
    PinnedBuffer<unsigned> host_count;
    DeviceBuffer<std::uint8_t> frame, source, level_img[kMaxLevels], level_mask[kMaxLevels];
    DeviceBuffer<float> ratio;
    DeviceBuffer<RawPoint> points;
    DeviceBuffer<unsigned> counts;

    // The cascade on levels already in level_img[0] (and level_mask[0] when masked).
    void run_levels(int w, int h, bool masked, const Params& p, int levels, std::vector<RawPoint>& out) {
        levels = std::clamp(levels, 1, kMaxLevels);
        const dim3 block(32, 8);
        const unsigned capacity = static_cast<unsigned>(std::max<std::size_t>(static_cast<std::size_t>(w) * h / 4, 4096));
        points.reserve(static_cast<std::size_t>(capacity) * kMaxLevels);
        counts.reserve(kMaxLevels);
        check(cudaMemsetAsync(counts.ptr, 0, kMaxLevels * sizeof(unsigned), stream), "cudaMemsetAsync");
        int lw[kMaxLevels], lh[kMaxLevels], used = 0;
        ratio.reserve(static_cast<std::size_t>(w) * h);
        for (int k = 0; k < levels; ++k) {
            if (k > 0) {
                if (lw[k - 1] < 24 || lh[k - 1] < 24) break;
                lw[k] = lw[k - 1] / 2, lh[k] = lh[k - 1] / 2;
                level_img[k].reserve(static_cast<std::size_t>(lw[k]) * lh[k]);
                downsample_kernel<<<grid_for(lw[k], lh[k], block), block, 0, stream>>>(level_img[k - 1].ptr, lw[k - 1], lw[k], lh[k], level_img[k].ptr);
                if (masked) {
                    level_mask[k].reserve(static_cast<std::size_t>(lw[k]) * lh[k]);
                    downsample_mask_kernel<<<grid_for(lw[k], lh[k], block), block, 0, stream>>>(level_mask[k - 1].ptr, lw[k - 1], lw[k], lh[k], level_mask[k].ptr);
                }
            } else {
                lw[0] = w, lh[0] = h;
            }
            used = k + 1;
            if (lw[k] < 11 || lh[k] < 11) continue;
            ratio_kernel<<<grid_for(lw[k], lh[k], block), block, 0, stream>>>(level_img[k].ptr, lw[k], lh[k], p.min_laplacian, p.min_ratio,
                                                                              p.gradient_floor, ratio.ptr);
            candidate_kernel<<<grid_for(lw[k], lh[k], block), block, 0, stream>>>(level_img[k].ptr, masked ? level_mask[k].ptr : nullptr,
                                                                                  ratio.ptr, lw[k], lh[k], p, k,
                                                                                  points.ptr + static_cast<std::size_t>(k) * capacity,
                                                                                  counts.ptr + k, capacity);
        }
        check(cudaGetLastError(), "kernel launch");
        host_count.reserve(kMaxLevels);
        check(cudaMemcpyAsync(host_count.ptr, counts.ptr, kMaxLevels * sizeof(unsigned), cudaMemcpyDeviceToHost, stream), "count download");
        check(cudaStreamSynchronize(stream), "synchronize");
        std::size_t total = 0;
        for (int k = 0; k < used; ++k) total += std::min(host_count.ptr[k], capacity);
        host_points.reserve(std::max<std::size_t>(total, 1));
        std::size_t at = 0;
        for (int k = 0; k < used; ++k) {
            const std::size_t n = std::min(host_count.ptr[k], capacity);
            if (n == 0) continue;
            check(cudaMemcpyAsync(host_points.ptr + at, points.ptr + static_cast<std::size_t>(k) * capacity, n * sizeof(RawPoint),
                                  cudaMemcpyDeviceToHost, stream), "point download");
            at += n;
        }
        check(cudaStreamSynchronize(stream), "synchronize");
        // Threads append in any order; the CPU finds points level by level in row-major order.
        std::sort(host_points.ptr, host_points.ptr + at, [](const RawPoint& a, const RawPoint& b) {
            return a.level != b.level ? a.level < b.level : a.y != b.y ? a.y < b.y : a.x < b.x;
        });
        out.insert(out.end(), host_points.ptr, host_points.ptr + at);
    }
};

RidgeGpu::RidgeGpu() : impl_(std::make_unique<Impl>()) {
    std::string why;
    if (!device_available(&why)) throw DeviceError(why);
    check(cudaSetDevice(impl_->device), "cudaSetDevice");
    cudaDeviceProp prop{};
    check(cudaGetDeviceProperties(&prop, impl_->device), "cudaGetDeviceProperties");
    impl_->name = "cuda:" + std::to_string(impl_->device) + " (" + prop.name + ")";
    check(cudaStreamCreateWithFlags(&impl_->stream, cudaStreamNonBlocking), "cudaStreamCreate");
}

RidgeGpu::~RidgeGpu() {
    if (impl_ && impl_->stream) cudaStreamDestroy(impl_->stream);
}

std::string RidgeGpu::name() const { return impl_->name; }

void RidgeGpu::detect_levels(const std::uint8_t* grey, int width, int height, int stride, const std::uint8_t* valid,
                             const Params& params, int levels, std::vector<RawPoint>& out) {
    Impl& m = *impl_;
    const std::size_t n = static_cast<std::size_t>(width) * height;
    m.host_in.reserve(2 * n);
    for (int y = 0; y < height; ++y) std::memcpy(m.host_in.ptr + static_cast<std::size_t>(y) * width, grey + static_cast<long>(y) * stride, width);
    if (valid) std::memcpy(m.host_in.ptr + n, valid, n);
    m.level_img[0].reserve(n);
    check(cudaMemcpyAsync(m.level_img[0].ptr, m.host_in.ptr, n, cudaMemcpyHostToDevice, m.stream), "upload");
    if (valid) {
        m.level_mask[0].reserve(n);
        check(cudaMemcpyAsync(m.level_mask[0].ptr, m.host_in.ptr + n, n, cudaMemcpyHostToDevice, m.stream), "upload");
    }
    m.run_levels(width, height, valid != nullptr, params, levels, out);
}

void RidgeGpu::warp_detect_levels(const std::uint8_t* bgr, int width, int height, int stride, const WarpParams& warp, Band band,
                                  int grid_w, int grid_h, const Params& params, int levels, std::vector<RawPoint>& out) {
    Impl& m = *impl_;
    // Only the band's rows travel to the GPU.
    const std::size_t row_bytes = static_cast<std::size_t>(width) * 3;
    const int rows = band.vmax - band.vmin + 1;
    m.host_in.reserve(row_bytes * height);
    for (int y = band.vmin; y <= band.vmax; ++y)
        std::memcpy(m.host_in.ptr + static_cast<std::size_t>(y) * row_bytes, bgr + static_cast<long>(y) * stride, row_bytes);
    m.frame.reserve(row_bytes * height);
    check(cudaMemcpyAsync(m.frame.ptr + static_cast<std::size_t>(band.vmin) * row_bytes, m.host_in.ptr + static_cast<std::size_t>(band.vmin) * row_bytes,
                          row_bytes * rows, cudaMemcpyHostToDevice, m.stream), "upload");
    m.source.reserve(static_cast<std::size_t>(width) * height);
    const dim3 block(32, 8);
    grey_kernel<<<grid_for(width, rows, block), block, 0, m.stream>>>(m.frame.ptr, width, static_cast<int>(row_bytes), band.vmin, band.vmax, m.source.ptr);
    const std::size_t n = static_cast<std::size_t>(grid_w) * grid_h;
    m.level_img[0].reserve(n);
    m.level_mask[0].reserve(n);
    WarpParams wp = warp;
    wp.src_width = width, wp.src_height = height;
    warp_kernel<<<grid_for(grid_w, grid_h, block), block, 0, m.stream>>>(m.source.ptr, width, wp, band, grid_w, grid_h, m.level_img[0].ptr,
                                                                         m.level_mask[0].ptr);
    m.run_levels(grid_w, grid_h, true, params, levels, out);
}

} // namespace lanemap::loc::cuda
