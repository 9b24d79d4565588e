#include "lanemap/localizer/image_io.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace lanemap::loc {
namespace {

RasterImage load(const std::string& path, int flags, int channels) {
    if (!std::filesystem::is_regular_file(path)) throw InputError("image '" + path + "' does not exist");
    cv::Mat m = cv::imread(path, flags);
    if (m.empty()) throw InputError("cannot decode image '" + path + "'");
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
    if (!cv::imencode(".png", m, bytes)) throw Error("cannot encode PNG for '" + path + "'");
    AtomicFile out(path);
    {
        std::ofstream f(out.temp_path(), std::ios::binary);
        f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        if (!f) throw Error("cannot write '" + out.temp_path() + "'");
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
