#include "lanemap/map/output_guard.hpp"

#include "lanemap/map/error.hpp"
#include "temp_registry.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <sys/statvfs.h>
#include <unistd.h>

namespace lanemap {
namespace {

namespace fs = std::filesystem;

/// The path with every existing part resolved (links, "..", "."), the rest appended as written.
fs::path resolved(const std::string& p) {
    std::error_code ec;
    fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
    if (ec) r = fs::absolute(p).lexically_normal();
    return r;
}

/// True when `inner` is `outer` or lies below it (both resolved).
bool within(const fs::path& inner, const fs::path& outer) {
    auto i = inner.begin();
    for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
        if (o->empty()) continue; // a trailing separator
        if (i == inner.end() || *i != *o) return false;
    }
    return true;
}

bool pid_is_gone(long pid) {
    if (pid <= 0 || pid == static_cast<long>(::getpid())) return false;
    return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

} // namespace

void refuse_output_over_input(const std::string& output, const std::vector<std::string>& inputs,
                              const std::vector<std::string>& reserved_in_dirs) {
    std::error_code ec;
    const fs::path out = resolved(output);
    const bool out_exists = fs::exists(output, ec);
    for (const auto& in : inputs) {
        if (in.empty() || !fs::exists(in, ec)) continue;
        if (out_exists && fs::equivalent(output, in, ec))
            throw InputError("output '" + output + "' is the input '" + in + "'; not overwritten");
        const fs::path inp = resolved(in);
        if (out_exists && fs::is_directory(output, ec) && within(inp, out))
            throw InputError("output '" + output + "' holds the input '" + in + "'; not replaced");
        if (fs::is_directory(in, ec) && within(out, inp) && out != inp) {
            const fs::path first = *out.lexically_relative(inp).begin();
            if (std::find(reserved_in_dirs.begin(), reserved_in_dirs.end(), first.string()) != reserved_in_dirs.end())
                throw InputError("output '" + output + "' is part of the input '" + in + "'; not overwritten");
        }
    }
}

void refuse_same_outputs(const std::vector<std::string>& outputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i)
        for (std::size_t j = i + 1; j < outputs.size(); ++j)
            if (!outputs[i].empty() && !outputs[j].empty() && resolved(outputs[i]) == resolved(outputs[j]))
                throw InputError("two outputs are the same file '" + outputs[i] + "'");
}

std::string temporary_name_for(const std::string& target) {
    const fs::path t(target);
    std::string name = "."; // built by appending: GCC 12 warns falsely (-Wrestrict) on "." + string
    name += t.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    return (t.parent_path() / name).string();
}

void remove_stale_temporaries(const std::string& target) {
    const fs::path t(target);
    const fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
    std::string prefix = ".";
    prefix += t.filename().string();
    prefix += ".tmp-";
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        std::size_t k = prefix.size();
        long pid = 0;
        while (k < name.size() && name[k] >= '0' && name[k] <= '9' && pid < 1000000000L) pid = pid * 10 + (name[k++] - '0');
        const std::string rest = name.substr(k);
        if (k == prefix.size() || !(rest.empty() || rest == "-journal" || rest == ".yaml" || rest == "-old")) continue;
        if (!pid_is_gone(pid)) continue;
        std::error_code rm;
        fs::remove_all(it->path(), rm);
    }
}

bool interrupted() { return detail::interrupt_flag(); }

void check_interrupted() {
    if (interrupted()) throw Interrupted("interrupted; the partial output was removed");
}

void require_writable_directory(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError("output directory '" + dir + "' does not exist");
    if (::access(dir.c_str(), W_OK) != 0) {
        struct statvfs vfs {};
        if (errno == EROFS || (::statvfs(dir.c_str(), &vfs) == 0 && (vfs.f_flag & ST_RDONLY)))
            throw InputError("output directory '" + dir + "' is on a read-only file system");
        throw InputError("output directory '" + dir + "' is not writable");
    }
}

bool disk_full(const std::string& dir) {
    struct statvfs vfs {};
    return ::statvfs(dir.empty() ? "." : dir.c_str(), &vfs) == 0 && vfs.f_bavail == 0;
}

void throw_write_failure(const std::string& output, int err) {
    if (err != ENOSPC && disk_full(fs::path(output).parent_path().string())) err = ENOSPC;
    throw Error("cannot write '" + output + "': " + (err ? std::strerror(err) : "write failed"));
}

void AtomicDir::fail_write(int err) const { throw_write_failure(path_, err); }

void AtomicDir::rethrow_write_failure() const {
    if (disk_full(fs::path(path_).parent_path().string())) fail_write(ENOSPC);
    throw;
}

AtomicDir::AtomicDir(std::string path, bool overwrite, Owned owned) : overwrite_(overwrite), owned_(std::move(owned)) {
    std::error_code ec;
    // "." or "logs/" name a directory by its parent's entry: work with that entry.
    fs::path p = fs::path(path).lexically_normal();
    if (p.filename().empty() || p.filename() == "." || p.filename() == "..") p = fs::absolute(p).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();
    const fs::path cwd = resolved(".");
    if (within(cwd, resolved(p.string())))
        throw InputError("output '" + path + "' is the current directory or holds it; not replaced");
    path_ = p.string();
    const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    require_writable_directory(parent.string());
    if (fs::exists(fs::symlink_status(p, ec))) {
        if (!overwrite_) throw InputError("output '" + path + "' exists (use --overwrite to replace it)");
        std::string why;
        if (fs::is_symlink(fs::symlink_status(p, ec)) || !fs::is_directory(p, ec))
            throw InputError("output '" + path + "' exists and is not a directory lanemap wrote; not replaced, whatever --overwrite says");
        if (!owned_(path_, &why))
            throw InputError("output '" + path + "' holds files lanemap did not write (" + why + "); not replaced, whatever --overwrite says");
    }
    remove_stale_temporaries(path_);
    temp_ = temporary_name_for(path_);
    fs::remove_all(temp_, ec);
    if (!fs::create_directory(temp_, ec)) throw InputError("cannot create '" + temp_ + "': " + ec.message());
    detail::register_temp_dir();
}

AtomicDir::~AtomicDir() {
    if (!committed_) {
        std::error_code ec;
        fs::remove_all(temp_, ec);
    }
    detail::unregister_temp_dir();
}

void AtomicDir::commit() {
    check_interrupted();
    std::error_code ec;
    const std::string aside = temp_ + "-old";
    bool moved_aside = false;
    if (fs::exists(fs::symlink_status(path_, ec))) {
        std::string why;
        if (!overwrite_ || !fs::is_directory(path_, ec) || !owned_(path_, &why))
            throw InputError("output '" + path_ + "' changed while it was written (" + why + "); not replaced");
        fs::remove_all(aside, ec);
        if (std::rename(path_.c_str(), aside.c_str()) != 0)
            throw Error("cannot move '" + path_ + "' aside: " + std::strerror(errno));
        moved_aside = true;
    }
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
        const std::string err = std::strerror(errno);
        if (moved_aside) std::rename(aside.c_str(), path_.c_str());
        throw Error("cannot rename '" + temp_ + "' to '" + path_ + "': " + err);
    }
    committed_ = true;
    if (moved_aside) fs::remove_all(aside, ec);
}

} // namespace lanemap
