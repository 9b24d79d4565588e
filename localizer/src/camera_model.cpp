#include "lanemap/localizer/camera_model.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"

#include <cerrno>
#include <fstream>
#include <opencv2/core.hpp>

#include <filesystem>

namespace lanemap::loc {

CameraModel CameraModel::for_image(int width, int height) const {
    CameraModel cam = *this;
    if (cam.image_width > 0 && cam.image_width != width) {
        const double s = static_cast<double>(width) / cam.image_width;
        cam.fx *= s, cam.fy *= s, cam.cx *= s, cam.cy *= s;
    }
    cam.image_width = width, cam.image_height = height;
    return cam;
}

CameraModel CameraModel::load(const std::string& path) {
    if (!std::filesystem::exists(path)) throw InputError("camera file '" + path + "' does not exist");
    CameraModel c;
    try {
        cv::FileStorage fs(path, cv::FileStorage::READ);
        if (!fs.isOpened()) throw InputError("cannot read camera file '" + path + "'");
        cv::Mat k, d;
        fs["camera_matrix"] >> k;
        fs["distortion_coefficients"] >> d;
        if (k.rows != 3 || k.cols != 3) throw InputError("camera file '" + path + "' has no 3x3 camera_matrix");
        k.convertTo(k, CV_64F);
        c.fx = k.at<double>(0, 0), c.fy = k.at<double>(1, 1), c.cx = k.at<double>(0, 2), c.cy = k.at<double>(1, 2);
        if (!d.empty()) {
            d.convertTo(d, CV_64F);
            for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i) c.distortion[i] = d.at<double>(i);
        }
        fs["image_width"] >> c.image_width;
        fs["image_height"] >> c.image_height;
        if (!fs["camera_height"].empty()) fs["camera_height"] >> c.mount_height;
        if (!fs["pitch"].empty()) fs["pitch"] >> c.pitch;
        if (!fs["roll"].empty()) fs["roll"] >> c.roll;
        if (!fs["yaw"].empty()) fs["yaw"] >> c.yaw;
        if (!fs["x_offset"].empty()) fs["x_offset"] >> c.x_offset;
        if (!fs["y_offset"].empty()) fs["y_offset"] >> c.y_offset;
    } catch (const cv::Exception& e) {
        // e.err is OpenCV's one-line reason; e.msg adds source locations and a newline.
        throw InputError("camera file '" + path + "' is not an OpenCV YAML camera (camera_matrix must be a 3x3 !!opencv-matrix, the rest numbers; OpenCV: " +
                         printable(e.err) + ")");
    }
    if (!(c.fx > 0 && c.fy > 0)) throw InputError("camera file '" + path + "': focal lengths must be positive");
    if (!(c.mount_height > 0)) throw InputError("camera file '" + path + "': camera_height must be positive");
    return c;
}

void CameraModel::save(const std::string& path) const {
    // FileStorage writes to memory here: writing a file through it reports no failed write (a full
    // disk would leave a short file to be renamed over the output), so the text is written and
    // checked as any other output.
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "image_width" << image_width << "image_height" << image_height;
    cv::Mat k = (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1);
    cv::Mat d(1, 5, CV_64F);
    for (int i = 0; i < 5; ++i) d.at<double>(i) = distortion[i];
    fs << "camera_matrix" << k << "distortion_coefficients" << d;
    fs << "camera_height" << mount_height << "pitch" << pitch << "roll" << roll << "yaw" << yaw;
    fs << "x_offset" << x_offset << "y_offset" << y_offset;
    const std::string text = fs.releaseAndGetString();
    AtomicFile out(path);
    {
        std::ofstream f(out.temp_path(), std::ios::binary);
        f << text;
        f.close();
        if (!f) out.fail_write(errno);
    }
    out.commit();
}

} // namespace lanemap::loc
