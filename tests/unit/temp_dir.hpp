#pragma once
// A folder of the test's own under the system's temporary directory, removed with everything in it
// when the test is done.
#include <filesystem>
#include <string>
#include <unistd.h>

namespace lanemap::test {

struct TempDir {
    std::filesystem::path dir;
    /// `name`: what the folder is for, so that two test programs never share one.
    explicit TempDir(const std::string& name) {
        dir = std::filesystem::temp_directory_path() / ("lanemap-" + name + "-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    ~TempDir() { std::filesystem::remove_all(dir); }
    std::string file(const std::string& n) const { return (dir / n).string(); }
};

} // namespace lanemap::test
