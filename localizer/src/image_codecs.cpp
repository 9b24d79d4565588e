#include "lanemap/localizer/image_codecs.hpp"

#include "lanemap/map/lazy_library.hpp"

#include <opencv2/imgcodecs.hpp> // declarations only: the library is opened below, not linked

#ifndef LANEMAP_IMGCODECS_SONAME
#error "LANEMAP_IMGCODECS_SONAME (OpenCV imgcodecs' SONAME) is set by localizer/CMakeLists.txt"
#endif

namespace lanemap::loc::codecs {

namespace {
// The types of the overloads called, from OpenCV's declarations (decltype does not use the symbols).
using Decode = decltype(static_cast<cv::Mat (*)(cv::InputArray, int)>(&cv::imdecode));
using Encode = decltype(static_cast<bool (*)(const cv::String&, cv::InputArray, std::vector<uchar>&, const std::vector<int>&)>(&cv::imencode));
using Read = decltype(static_cast<cv::Mat (*)(const cv::String&, int)>(&cv::imread));
using Write = decltype(static_cast<bool (*)(const cv::String&, cv::InputArray, const std::vector<int>&)>(&cv::imwrite));

struct Api {
    Decode decode = nullptr;
    Encode encode = nullptr;
    Read read = nullptr;
    Write write = nullptr;
};

template <typename F>
F resolve(void* h, const char* symbol, const char* what) {
    return reinterpret_cast<F>(library_symbol(h, LANEMAP_IMGCODECS_SONAME, symbol, what));
}

// The symbols are the Itanium C++ ABI names of those overloads (libstdc++'s std::__cxx11::string),
// as `nm -D` lists them.
Api load() {
    void* h = open_library(LANEMAP_IMGCODECS_SONAME, "reading and writing images", LANEMAP_IMGCODECS_PACKAGE);
    Api a;
    a.decode = resolve<Decode>(h, "_ZN2cv8imdecodeERKNS_11_InputArrayEi", "cv::imdecode");
    a.encode = resolve<Encode>(h, "_ZN2cv8imencodeERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERKNS_11_InputArrayERSt6vectorIhSaIhEERKSB_IiSaIiEE",
                               "cv::imencode");
    a.read = resolve<Read>(h, "_ZN2cv6imreadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi", "cv::imread");
    a.write = resolve<Write>(h, "_ZN2cv7imwriteERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERKNS_11_InputArrayERKSt6vectorIiSaIiEE", "cv::imwrite");
    return a;
}

const Api& api() {
    static const Api a = load();
    return a;
}
} // namespace

cv::Mat decode(const std::vector<std::uint8_t>& bytes, int flags) { return api().decode(bytes, flags); }
bool encode(const std::string& ext, const cv::Mat& image, std::vector<std::uint8_t>& out) { return api().encode(ext, image, out, {}); }
cv::Mat read(const std::string& path, int flags) { return api().read(path, flags); }
bool write(const std::string& path, const cv::Mat& image) { return api().write(path, image, {}); }

} // namespace lanemap::loc::codecs
