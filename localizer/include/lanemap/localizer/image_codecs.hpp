#pragma once
// OpenCV's image codecs (imgcodecs), loaded on the first image read or written, not when lanemap
// starts.
//
// Linked directly, imgcodecs and what it pulls in (GDAL, GDCM, OpenEXR, libheif and their own
// dependencies: 140 libraries) cost every run of every command about 0.1 s in the dynamic loader
// (an empty program linked to it starts in 120 ms, to OpenCV's core and imgproc in 13 ms). The four
// functions lanemap calls are resolved with dlsym under their C++ names; their types come from
// OpenCV's own declarations, so a signature that changes fails to compile.
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace lanemap::loc::codecs {

/// cv::imdecode. Throws lanemap::Error where the library cannot be loaded.
cv::Mat decode(const std::vector<std::uint8_t>& bytes, int flags);
/// cv::imencode (`ext` such as ".png").
bool encode(const std::string& ext, const cv::Mat& image, std::vector<std::uint8_t>& out);
/// cv::imread.
cv::Mat read(const std::string& path, int flags);
/// cv::imwrite.
bool write(const std::string& path, const cv::Mat& image);

} // namespace lanemap::loc::codecs
