// bench/detect: ms per 1280x720 frame, BGR in -> bird's-eye -> marking points, on one core: lanemap's
// detector next to a straightforward OpenCV implementation of the same steps, timed in the same run.
//   bench_detect CAMERA_CAL_DIR FRAME... (the first frame must show a straight road: it calibrates)
#include "lanemap/localizer/calibration.hpp"
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/ground_calibration.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/localizer/ridge_engine.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace lanemap::loc;

namespace {

struct CvPoint {
    float x, y, angle, strength;
};

// The same cascade with OpenCV's building blocks: warpPerspective, Sobel (5 for the Laplacian and
// gradient, 9 for the Hessian) over whole images, per-pixel eigenvalues, NMS across the ridge.
std::vector<CvPoint> opencv_detect(const cv::Mat& bgr, const cv::Mat& ground_to_image, const BirdsEyeSpec& spec, const ridge::Params& p, int levels) {
    cv::Mat channels[3];
    cv::split(bgr, channels);
    cv::Mat grey = cv::max(channels[1], channels[2]);
    cv::Mat be;
    cv::warpPerspective(grey, be, ground_to_image, cv::Size(spec.width(), spec.height()), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    std::vector<CvPoint> out;
    cv::Mat level = be;
    for (int k = 0; k < levels; ++k) {
        if (k > 0) cv::resize(level, level, cv::Size(level.cols / 2, level.rows / 2), 0, 0, cv::INTER_AREA);
        cv::Mat lxx, lyy, gx, gy, hxx, hyy, hxy;
        cv::Sobel(level, lxx, CV_32F, 2, 0, 5, 1.0 / 64);
        cv::Sobel(level, lyy, CV_32F, 0, 2, 5, 1.0 / 64);
        cv::Sobel(level, gx, CV_32F, 1, 0, 5, 1.0 / 128);
        cv::Sobel(level, gy, CV_32F, 0, 1, 5, 1.0 / 128);
        cv::Mat mag, ratio;
        cv::magnitude(gx, gy, mag);
        ratio = -(lxx + lyy) / (mag + p.gradient_floor);
        cv::Mat keep = (-(lxx + lyy) >= p.min_laplacian) & (ratio >= p.min_ratio);
        ratio.setTo(0, ~keep);
        cv::Sobel(level, hxx, CV_32F, 2, 0, 9, 1.0 / 16384);
        cv::Sobel(level, hyy, CV_32F, 0, 2, 9, 1.0 / 16384);
        cv::Sobel(level, hxy, CV_32F, 1, 1, 9, 1.0 / 16384);
        cv::Mat g9x, g9y;
        cv::Sobel(level, g9x, CV_32F, 1, 0, 9, 1.0 / 32768);
        cv::Sobel(level, g9y, CV_32F, 0, 1, 9, 1.0 / 32768);
        const float scale = static_cast<float>(1 << k);
        for (int y = 5; y < level.rows - 5; ++y)
            for (int x = 5; x < level.cols - 5; ++x) {
                const float r = ratio.at<float>(y, x);
                if (r <= 0) continue;
                const float a = hxx.at<float>(y, x), b = hxy.at<float>(y, x), c = hyy.at<float>(y, x);
                const float tr = 0.5f * (a + c), d = std::sqrt(0.25f * (a - c) * (a - c) + b * b);
                const float l1 = tr - d, l2 = tr + d;
                if (-l1 < p.min_strength || std::fabs(l2) > p.max_eigen_ratio * std::fabs(l1)) continue;
                float nx = b, ny = l1 - a;
                if ((l1 - c) * (l1 - c) + b * b > nx * nx + ny * ny) nx = l1 - c, ny = b;
                const float n = std::hypot(nx, ny);
                if (n <= 0) continue;
                nx /= n, ny /= n;
                const float t = -(g9x.at<float>(y, x) * nx + g9y.at<float>(y, x) * ny) / l1;
                if (std::fabs(t) > p.max_offset) continue;
                const int dx = std::fabs(nx) > 0.4142f * std::fabs(ny) ? (nx > 0 ? 1 : -1) : 0;
                const int dy = std::fabs(ny) > 0.4142f * std::fabs(nx) ? (ny > 0 ? 1 : -1) : 0;
                if (!(r > ratio.at<float>(y - dy, x - dx) && r >= ratio.at<float>(y + dy, x + dx))) continue;
                out.push_back({(x + t * nx) * scale, (y + t * ny) * scale, std::atan2(nx, -ny), -l1});
            }
    }
    return out;
}

double now_ms() { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: bench_detect CAMERA_CAL_DIR STRAIGHT_FRAME [FRAME...]\n");
        return 2;
    }
    cv::setNumThreads(1);
    const auto cal = calibrate_chessboard(image_files({argv[1]}), 9, 6, 0.025);
    std::vector<RasterImage> frames;
    for (int i = 2; i < argc; ++i) frames.push_back(load_bgr(argv[i]));
    const auto fit = fit_ground_from_lanes(frames[0].pixels.data(), frames[0].width, frames[0].height, frames[0].stride(), cal.camera, 3.7);
    const CameraModel cam = fit.camera;
    DetectorOptions opts;
    Detector det(opts, cam);
    const BirdsEyeSpec& spec = opts.birdseye;
    // The OpenCV version gets the plain homography (no lens model: warpPerspective cannot apply one).
    const GroundHomography g(cam);
    cv::Mat H(3, 3, CV_64F);
    {
        const auto& R = g.rotation();
        const double c[3] = {cam.x_offset, cam.y_offset, cam.mount_height};
        double t[3];
        for (int i = 0; i < 3; ++i) t[i] = -(R[3 * i] * c[0] + R[3 * i + 1] * c[1] + R[3 * i + 2] * c[2]);
        // camera point of bird's-eye pixel (col, row): a * col + b * row + d
        const double res = spec.resolution;
        const double A[3] = {-R[1] * res, -R[4] * res, -R[7] * res}, B[3] = {-R[0] * res, -R[3] * res, -R[6] * res};
        const double D[3] = {R[0] * spec.x_max + R[1] * spec.half_width + t[0], R[3] * spec.x_max + R[4] * spec.half_width + t[1],
                             R[6] * spec.x_max + R[7] * spec.half_width + t[2]};
        const double K[9] = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
        for (int i = 0; i < 3; ++i) {
            const double ka = K[3 * i] * A[0] + K[3 * i + 1] * A[1] + K[3 * i + 2] * A[2];
            const double kb = K[3 * i] * B[0] + K[3 * i + 1] * B[1] + K[3 * i + 2] * B[2];
            const double kd = K[3 * i] * D[0] + K[3 * i + 1] * D[1] + K[3 * i + 2] * D[2];
            H.at<double>(i, 0) = ka, H.at<double>(i, 1) = kb, H.at<double>(i, 2) = kd;
        }
    }
    ridge::Params params = opts.ridge.params;
    const int levels = 2;
    std::vector<cv::Mat> mats;
    for (auto& f : frames) mats.emplace_back(f.height, f.width, CV_8UC3, f.pixels.data());
    // Interleaved rounds, medians: the machines are noisy. The detector twice: as it runs (AVX2 loops
    // where the CPU has them) and with the plain x86-64 loops.
    std::vector<double> ours, plain, theirs;
    std::size_t n_ours = 0, n_plain = 0, n_theirs = 0;
    const bool vector = cpu_vector_available();
    for (int round = 0; round < 15; ++round) {
        double t0 = now_ms();
        for (auto& f : frames) n_ours += det.detect(f.pixels.data(), f.width, f.height, f.stride()).size();
        ours.push_back((now_ms() - t0) / static_cast<double>(frames.size()));
        if (vector) {
            set_cpu_vector(false);
            t0 = now_ms();
            for (auto& f : frames) n_plain += det.detect(f.pixels.data(), f.width, f.height, f.stride()).size();
            plain.push_back((now_ms() - t0) / static_cast<double>(frames.size()));
            set_cpu_vector(true);
        }
        t0 = now_ms();
        for (auto& m : mats) n_theirs += opencv_detect(m, H, spec, params, levels).size();
        theirs.push_back((now_ms() - t0) / static_cast<double>(frames.size()));
    }
    if (n_plain != 0 && n_plain != n_ours) {
        std::fprintf(stderr, "bench_detect: the plain loops found %zu points, the AVX2 ones %zu\n", n_plain, n_ours);
        return 1;
    }
    std::sort(plain.begin(), plain.end());
    std::sort(ours.begin(), ours.end());
    std::sort(theirs.begin(), theirs.end());
    const double a = ours[ours.size() / 2], b = theirs[theirs.size() / 2];
    // The CUDA column: the whole detect call, upload and download included, same frames.
    std::string why, gpu_name;
    double c = -1;
    std::size_t n_gpu = 0;
    if (cuda_available(&why)) {
        DetectorOptions go = opts;
        go.device = Device::cuda;
        Detector gpu(go, cam);
        gpu_name = gpu.device_name();
        for (auto& f : frames) gpu.detect(f.pixels.data(), f.width, f.height, f.stride()); // warm-up: buffers, kernels
        std::vector<double> gt;
        for (int round = 0; round < 15; ++round) {
            const double t0 = now_ms();
            for (auto& f : frames) n_gpu += gpu.detect(f.pixels.data(), f.width, f.height, f.stride()).size();
            gt.push_back((now_ms() - t0) / static_cast<double>(frames.size()));
        }
        std::sort(gt.begin(), gt.end());
        c = gt[gt.size() / 2];
    }
    std::printf("frames: %zu of %dx%d, bird's-eye %dx%d at %.2f m/px (%.0f-%.0f m ahead, +-%.0f m), one core\n", frames.size(),
                frames[0].width, frames[0].height, spec.width(), spec.height(), spec.resolution, spec.x_min, spec.x_max, spec.half_width);
    std::printf("lanemap detector:  %7.2f ms/frame  (%zu points per frame, after chains)\n", a, n_ours / (15 * frames.size()));
    if (vector)
        std::printf("  plain loops:     %7.2f ms/frame  (x86-64 without AVX2, same points; AVX2 %.2fx faster)\n", plain[plain.size() / 2],
                    plain[plain.size() / 2] / a);
    else
        std::printf("  (this CPU has no AVX2: the plain loops ran)\n");
    std::printf("OpenCV reference:  %7.2f ms/frame  (%zu points per frame, before chains)\n", b, n_theirs / (15 * frames.size()));
    std::printf("speed-up: %.2fx  (goals: <= 2 ms per frame, >= 2x)\n", b / a);
    if (c > 0) {
        std::printf("CUDA %s: %7.3f ms/frame incl. upload and download  (%zu points per frame)\n", gpu_name.c_str(), c,
                    n_gpu / (15 * frames.size()));
        std::printf("CUDA vs CPU path: %.1fx  (goals: <= 0.3 ms per frame, >= 20x)\n", a / c);
    } else {
        std::printf("CUDA: not measured: %s\n", why.c_str());
    }
    return 0;
}
