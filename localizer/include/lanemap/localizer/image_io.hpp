#pragma once
// Image files for the detector and its overlays (OpenCV codecs behind a small interface, so callers do
// not depend on OpenCV).
#include <cstdint>
#include <string>
#include <vector>

namespace lanemap::loc {

/// An 8-bit image, interleaved BGR (channels 3) or grey (channels 1), rows packed.
struct RasterImage {
    int width = 0, height = 0, channels = 3;
    std::vector<std::uint8_t> pixels;
    int stride() const { return width * channels; }
    std::uint8_t* row(int y) { return pixels.data() + static_cast<std::size_t>(y) * stride(); }
};

/// The largest image read: 50 megapixels (an 8K frame is 33), 20,000 px a side; checked in the PNG or
/// JPEG header before decoding.
inline constexpr std::uint64_t kMaxImagePixels = 50'000'000, kMaxImageSide = 20'000;

/// Reads any image OpenCV decodes as BGR. Throws InputError naming the file: missing, damaged (one
/// line, libpng's and libjpeg's own messages held back) or larger than kMaxImagePixels.
RasterImage load_bgr(const std::string& path);
/// Reads an image as grey (e.g. a lane mask). Throws InputError.
RasterImage load_grey(const std::string& path);
/// Writes a PNG atomically. Throws Error.
void save_png(const std::string& path, const RasterImage& image);

/// The image files named by `args`: files as given, directories by their .png/.jpg/.jpeg files in
/// name order.
std::vector<std::string> image_files(const std::vector<std::string>& args);

} // namespace lanemap::loc
