#include "lanemap/localizer/image_io.hpp"

#include "lanemap/localizer/image_codecs.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"

#include <cerrno>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include <vector>

namespace lanemap::loc {
namespace {

/// Width and height from a PNG's IHDR or a JPEG's start-of-frame, before anything is decoded; 0, 0
/// for other formats (OpenCV's own limit applies to those).
std::pair<std::uint64_t, std::uint64_t> header_size(const std::vector<unsigned char>& b) {
    auto be16 = [&](std::size_t i) { return static_cast<std::uint64_t>(b[i]) << 8 | b[i + 1]; };
    auto be32 = [&](std::size_t i) { return be16(i) << 16 | be16(i + 2); };
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (b.size() >= 24 && std::equal(png, png + 8, b.begin())) return {be32(16), be32(20)};
    if (b.size() >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
        std::size_t i = 2;
        while (i + 9 < b.size() && b[i] == 0xFF) {
            const unsigned char m = b[i + 1];
            if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) return {be16(i + 7), be16(i + 5)};
            i += 2 + static_cast<std::size_t>(be16(i + 2));
        }
    }
    return {0, 0};
}

/// Runs fn with stderr sent to /dev/null: libpng and libjpeg print their own lines for a damaged file,
/// and lanemap's error must be the one line the user sees.
template <typename Fn>
auto quietly(Fn&& fn) {
    std::fflush(stderr);
    const int saved = ::dup(2), null = ::open("/dev/null", O_WRONLY);
    if (saved >= 0 && null >= 0) ::dup2(null, 2);
    struct Restore {
        int saved, null;
        ~Restore() {
            std::fflush(stderr);
            if (saved >= 0) ::dup2(saved, 2), ::close(saved);
            if (null >= 0) ::close(null);
        }
    } restore{saved, null};
    return fn();
}

RasterImage load(const std::string& path, int flags, int channels) {
    if (!std::filesystem::is_regular_file(path)) throw InputError("image '" + path + "' does not exist");
    std::vector<unsigned char> bytes;
    {
        std::ifstream f(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
        if (!f && !f.eof()) throw InputError("cannot read image '" + path + "'");
    }
    // The size from the header first: a small file can claim a huge image (a 389 KB PNG of
    // 20,000 x 20,000 px decodes to 1.2 GB).
    const auto [w, h] = header_size(bytes);
    if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels)
        throw InputError("image '" + path + "' is " + std::to_string(w) + " x " + std::to_string(h) + " px, more than lanemap reads (" +
                         std::to_string(kMaxImagePixels / 1000000) + " megapixels, " + std::to_string(kMaxImageSide) + " px a side)");
    cv::Mat m;
    try {
        m = quietly([&] { return codecs::decode(bytes, flags); });
    } catch (const cv::Exception& e) {
        throw InputError("cannot decode image '" + path + "': " + e.err);
    }
    if (m.empty()) throw InputError("cannot decode image '" + path + "' (damaged or not an image)");
    RasterImage out;
    out.width = m.cols, out.height = m.rows, out.channels = channels;
    out.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows * channels);
    for (int y = 0; y < m.rows; ++y) std::copy_n(m.ptr<std::uint8_t>(y), out.stride(), out.row(y));
    return out;
}

} // namespace

RasterImage load_bgr(const std::string& path) { return load(path, cv::IMREAD_COLOR, 3); }
RasterImage load_grey(const std::string& path) { return load(path, cv::IMREAD_GRAYSCALE, 1); }

void save_png(const std::string& path, const RasterImage& image) {
    const cv::Mat m(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                    const_cast<std::uint8_t*>(image.pixels.data()), static_cast<std::size_t>(image.stride()));
    std::vector<std::uint8_t> bytes;
    if (!codecs::encode(".png", m, bytes)) throw Error("cannot encode PNG for '" + path + "'");
    AtomicFile out(path);
    {
        std::ofstream f(out.temp_path(), std::ios::binary);
        f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        f.close();
        if (!f) out.fail_write(errno);
    }
    out.commit();
}

std::vector<std::string> image_files(const std::vector<std::string>& args) {
    std::vector<std::string> out;
    for (const auto& p : args) {
        if (!std::filesystem::is_directory(p)) {
            out.push_back(p);
            continue;
        }
        std::vector<std::string> found;
        for (const auto& e : std::filesystem::directory_iterator(p)) {
            auto ext = e.path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            if (e.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png")) found.push_back(e.path().string());
        }
        std::sort(found.begin(), found.end());
        out.insert(out.end(), found.begin(), found.end());
    }
    return out;
}

} // namespace lanemap::loc
