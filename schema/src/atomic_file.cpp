#include "lanemap/map/atomic_file.hpp"

#include "lanemap/map/error.hpp"

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

namespace lanemap {
namespace {

// Temporary files to remove if a signal ends the process. Plain arrays: the signal handler may only
// call async-signal-safe functions (unlink), so no std::string or locks there.
constexpr int kSlots = 8;
constexpr int kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];

extern "C" void on_signal(int sig) {
    for (int i = 0; i < kSlots; ++i) {
        if (g_used[i].load()) {
            ::unlink(g_paths[i]);
            // SQLite's side files, in case a journal mode other than OFF was in use.
            char side[kPathMax + 16];
            const std::size_t n = std::strlen(g_paths[i]);
            std::memcpy(side, g_paths[i], n);
            std::memcpy(side + n, "-journal", 9);
            ::unlink(side);
        }
    }
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

void install_handlers() {
    static const bool installed = [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) std::signal(sig, on_signal);
        return true;
    }();
    (void)installed;
}

int register_temp(const std::string& p) {
    install_handlers();
    if (p.size() >= kPathMax) return -1;
    for (int i = 0; i < kSlots; ++i) {
        if (!g_used[i].load()) {
            std::memcpy(g_paths[i], p.c_str(), p.size() + 1);
            g_used[i].store(true);
            return i;
        }
    }
    return -1;
}

void unregister_temp(const std::string& p) {
    for (int i = 0; i < kSlots; ++i) {
        if (g_used[i].load() && p == g_paths[i]) g_used[i].store(false);
    }
}

void fsync_path(const std::string& p, bool directory) {
    const int fd = ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

} // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    namespace fs = std::filesystem;
    const fs::path target(path_);
    fs::path dir = target.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError("output directory '" + dir.string() + "' does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw InputError("output directory '" + dir.string() + "' is not writable");
    temp_ = (dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
    fs::remove(temp_, ec); // a stale one from a killed run of the same pid
    register_temp(temp_);
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        std::filesystem::remove(temp_, ec);
        std::filesystem::remove(temp_ + "-journal", ec);
    }
    unregister_temp(temp_);
}

void AtomicFile::commit() {
    fsync_path(temp_, false);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
        throw Error("cannot rename '" + temp_ + "' to '" + path_ + "': " + std::strerror(errno));
    }
    committed_ = true;
    std::filesystem::path dir = std::filesystem::path(path_).parent_path();
    fsync_path(dir.empty() ? "." : dir.string(), true);
}

} // namespace lanemap
