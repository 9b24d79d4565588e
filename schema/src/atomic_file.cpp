#include "lanemap/map/atomic_file.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/output_guard.hpp"
#include "temp_registry.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace lanemap {
namespace {

void fsync_path(const std::string& p, bool directory) {
    const int fd = ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

} // namespace

void AtomicFile::check_target(const std::string& path) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    fs::path dir = target.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    require_writable_directory(dir.string());
    if (fs::is_directory(target, ec)) throw InputError("output '" + path + "' is a directory");
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    namespace fs = std::filesystem;
    check_target(path_);
    std::error_code ec;
    remove_stale_temporaries(path_);
    temp_ = temporary_name_for(path_);
    fs::remove(temp_, ec); // a stale one from a killed run of the same pid
    detail::register_temp_file(temp_);
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        std::filesystem::remove(temp_, ec);
        std::filesystem::remove(temp_ + "-journal", ec);
    }
    detail::unregister_temp_file(temp_);
}

void AtomicFile::fail_write(int err) const { throw_write_failure(path_, err); }

void AtomicFile::commit() {
    // A replaced file keeps its permissions (a private map stays private); rename() replaces a
    // symbolic link itself, never the file it points to.
    struct stat old {};
    if (::stat(path_.c_str(), &old) == 0) ::chmod(temp_.c_str(), old.st_mode & 07777);
    fsync_path(temp_, false);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
        throw Error("cannot rename '" + temp_ + "' to '" + path_ + "': " + std::strerror(errno));
    }
    committed_ = true;
    std::filesystem::path dir = std::filesystem::path(path_).parent_path();
    fsync_path(dir.empty() ? "." : dir.string(), true);
}

} // namespace lanemap
