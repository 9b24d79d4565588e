#pragma once
// Checks that stand between an output and the files it might destroy: an output is never one of the
// command's inputs (whatever the spelling: links, "./", "..", hard links), and a directory replaced as
// a whole must hold only what lanemap wrote there. Both hold whatever --overwrite says.
#include <functional>
#include <string>
#include <vector>

namespace lanemap {

/// Throws InputError when `output` is the same file or directory as one of `inputs`, or lies inside
/// an input directory at a path the reader of that directory reads (`reserved` names, the first path
/// component below the directory), or is a directory that holds an input.
/// @param output  the path to be written; need not exist
/// @param inputs  the paths the command reads (files or directories); missing ones are ignored
/// @param reserved_in_dirs  names inside input directories that are inputs too (e.g. a log's camera.yaml)
void refuse_output_over_input(const std::string& output, const std::vector<std::string>& inputs,
                              const std::vector<std::string>& reserved_in_dirs = {});

/// Throws InputError when two of `outputs` (empty strings skipped) name the same file.
void refuse_same_outputs(const std::vector<std::string>& outputs);

/// Removes ".NAME.tmp-PID" files and directories (and SQLite side files) beside `target` whose PID no
/// longer runs: what a killed run (SIGKILL cannot be caught) left behind. Only names of that exact form
/// are touched, so nothing but lanemap's own temporaries is ever removed.
void remove_stale_temporaries(const std::string& target);

/// The temporary name for `target` in this process: ".NAME.tmp-PID" in the target's directory.
std::string temporary_name_for(const std::string& target);

/// True when a SIGINT/SIGTERM/SIGHUP arrived while an AtomicDir was being written; long loops that
/// write one poll it (check_interrupted throws) so that unwinding removes the partial directory.
bool interrupted();
/// Throws Error("interrupted") when interrupted().
void check_interrupted();

/// A directory written under a temporary name beside the target and moved into place when complete.
/// An existing target is replaced only when `owned(target)` says lanemap wrote all of it (a log
/// directory, say); anything else is refused, --overwrite or not. The old directory is moved aside
/// before the new one moves in, and removed after, so a crash never leaves neither.
/// Throws InputError unless `dir` is a directory that this process can write: "does not exist",
/// "is on a read-only file system" or "is not writable", naming it.
void require_writable_directory(const std::string& dir);

/// Whether the file system holding `dir` has no space left for an unprivileged write.
bool disk_full(const std::string& dir);

/// Throws lanemap::Error "cannot write 'OUTPUT': REASON" for a failed write of `output` (a file or a
/// folder): `err` (an errno; 0 when a stream does not say), or ENOSPC whenever its disk is full.
[[noreturn]] void throw_write_failure(const std::string& output, int err);

class AtomicDir {
public:
    using Owned = std::function<bool(const std::string& dir, std::string* why)>;
    /// @param path      the final directory; its parent must exist and be writable
    /// @param overwrite whether an existing (owned) target may be replaced
    /// @param owned     says whether an existing directory is one lanemap may replace, and why not
    AtomicDir(std::string path, bool overwrite, Owned owned);
    AtomicDir(const AtomicDir&) = delete;
    AtomicDir& operator=(const AtomicDir&) = delete;
    /// Removes the temporary directory unless commit() ran.
    ~AtomicDir();

    const std::string& temp_path() const { return temp_; }
    const std::string& path() const { return path_; }
    /// Moves the temporary directory into place (replacing the old one). Throws Error on failure.
    void commit();

    /// Throws lanemap::Error for a write under the temporary directory that failed, naming the
    /// output folder (not the temporary) and why: `err` (an errno; 0 when a stream does not say), or
    /// "No space left on device" whenever the disk is full.
    [[noreturn]] void fail_write(int err) const;
    /// Inside a catch block around the writes: a full disk becomes fail_write(ENOSPC), anything else
    /// is rethrown as it was.
    [[noreturn]] void rethrow_write_failure() const;

private:
    std::string path_, temp_;
    bool overwrite_ = false, committed_ = false;
    Owned owned_;
};

} // namespace lanemap
