#include "temp_registry.hpp"

#include <atomic>
#include <csignal>
#include <cstring>
#include <unistd.h>

namespace lanemap::detail {
namespace {

// Plain arrays: the signal handler may only call async-signal-safe functions (unlink), so no
// std::string or locks there.
constexpr int kSlots = 8;
constexpr int kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_claimed[kSlots]; // taken by a writer (threads may race for a slot)
std::atomic<bool> g_used[kSlots];    // holds a complete path the handler may unlink
std::atomic<int> g_dirs{0};
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_signal(int sig) {
    if (g_dirs.load() > 0 && !g_interrupted) {
        g_interrupted = 1; // the directory's writer sees it and unwinds
        return;
    }
    for (int i = 0; i < kSlots; ++i) {
        if (g_used[i].load()) {
            ::unlink(g_paths[i]);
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

} // namespace

bool register_temp_file(const std::string& p) {
    install_handlers();
    if (p.size() >= kPathMax) return false;
    for (int i = 0; i < kSlots; ++i) {
        if (!g_claimed[i].exchange(true)) {
            std::memcpy(g_paths[i], p.c_str(), p.size() + 1);
            g_used[i].store(true);
            return true;
        }
    }
    return false;
}

void unregister_temp_file(const std::string& p) {
    for (int i = 0; i < kSlots; ++i) {
        if (g_used[i].load() && p == g_paths[i]) {
            g_used[i].store(false);
            g_claimed[i].store(false);
        }
    }
}

void register_temp_dir() {
    install_handlers();
    ++g_dirs;
}
void unregister_temp_dir() { --g_dirs; }
bool interrupt_flag() { return g_interrupted != 0; }

} // namespace lanemap::detail
