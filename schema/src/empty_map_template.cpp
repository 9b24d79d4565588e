#include "empty_map_template.hpp"

#include <zlib.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <vector>

namespace lanemap::detail {

namespace {
const EmptyMapTemplate* g_template = nullptr; // constant-initialised: no order to fear at start-up
} // namespace

void register_empty_map_template(const EmptyMapTemplate* t) { g_template = t; }
const EmptyMapTemplate* empty_map_template() { return g_template; }

bool write_empty_map_template(const std::string& path, int schema_version) {
    const EmptyMapTemplate* t = g_template;
    if (!t || t->schema_version != schema_version) return false;
    std::vector<unsigned char> bytes(t->size);
    uLongf size = static_cast<uLongf>(bytes.size());
    if (uncompress(bytes.data(), &size, t->deflated, static_cast<uLong>(t->deflated_size)) != Z_OK || size != bytes.size()) return false;
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) return false;
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
    }
    const bool ok = ::close(fd) == 0 && done == bytes.size();
    if (!ok) ::unlink(path.c_str());
    return ok;
}

} // namespace lanemap::detail
