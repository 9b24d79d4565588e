#include "lanemap/localizer/calibration.hpp"

#include "lanemap/localizer/image_codecs.hpp"

#include "lanemap/map/error.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <map>

namespace lanemap::loc {

CalibrationResult calibrate_chessboard(const std::vector<std::string>& images, int cols, int rows, double square) {
    if (cols < 2 || rows < 2) throw InputError("chessboard needs at least 2x2 inner corners");
    if (!(square > 0)) throw InputError("--square must be positive (metres)");
    CalibrationResult res;
    std::vector<cv::Point3f> board;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) board.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.0f);
    std::vector<std::vector<cv::Point3f>> object_points;
    std::vector<std::vector<cv::Point2f>> image_points;
    // Photos of another size than most (a resized or cropped one, as the Udacity set has) are skipped:
    // intrinsics hold for one image size only.
    std::vector<cv::Mat> loaded;
    std::map<std::pair<int, int>, int> sizes;
    for (const auto& path : images) {
        if (!std::filesystem::is_regular_file(path)) throw InputError("image '" + path + "' does not exist");
        cv::Mat img = codecs::read(path, cv::IMREAD_GRAYSCALE);
        if (img.empty()) throw InputError("cannot read image '" + path + "'");
        ++sizes[{img.cols, img.rows}];
        loaded.push_back(std::move(img));
    }
    const auto common = std::max_element(sizes.begin(), sizes.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
    const cv::Size size(common.first, common.second);
    for (std::size_t i = 0; i < images.size(); ++i) {
        const auto& path = images[i];
        const cv::Mat& img = loaded[i];
        if (img.size() != size) {
            res.skipped.push_back(path);
            continue;
        }
        std::vector<cv::Point2f> corners;
        if (!cv::findChessboardCorners(img, {cols, rows}, corners,
                                       cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE |
                                           cv::CALIB_CB_FAST_CHECK)) { // quick no on photos without the board
            res.skipped.push_back(path);
            continue;
        }
        cv::cornerSubPix(img, corners, {11, 11}, {-1, -1},
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-3));
        image_points.push_back(std::move(corners));
        object_points.push_back(board);
        res.used.push_back(path);
    }
    if (image_points.size() < 3) {
        throw InputError("the full " + std::to_string(cols) + "x" + std::to_string(rows) + " chessboard was found in " +
                         std::to_string(image_points.size()) + " of " + std::to_string(images.size()) +
                         " images; at least 3 are needed");
    }
    cv::Mat k, d;
    std::vector<cv::Mat> rvecs, tvecs;
    res.rms = cv::calibrateCamera(object_points, image_points, size, k, d, rvecs, tvecs);
    auto& c = res.camera;
    c.image_width = size.width, c.image_height = size.height;
    c.fx = k.at<double>(0, 0), c.fy = k.at<double>(1, 1), c.cx = k.at<double>(0, 2), c.cy = k.at<double>(1, 2);
    for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i) c.distortion[i] = d.at<double>(i);
    return res;
}

} // namespace lanemap::loc
