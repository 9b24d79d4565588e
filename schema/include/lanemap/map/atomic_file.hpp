#pragma once
// Output written under a temporary name beside the target and renamed over it only when complete, so
// a failed, interrupted or killed run never leaves a partial file or damages an existing one.
#include <string>

namespace lanemap {

class AtomicFile {
public:
    /// @param path the final output path; its directory must exist and be writable.
    explicit AtomicFile(std::string path);
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    /// Removes the temporary file unless commit() ran.
    ~AtomicFile();

    /// Throws InputError when `path` cannot be an output: its directory is missing or not writable,
    /// or it is a directory. Lets a command check all its outputs before it writes the first.
    static void check_target(const std::string& path);

    /// Where to write: ".NAME.tmp-PID" in the target's directory (same file system, so rename is atomic).
    const std::string& temp_path() const { return temp_; }
    const std::string& path() const { return path_; }

    /// fsyncs the temporary file and renames it over the target. Throws lanemap::Error on failure.
    void commit();

    /// Throws lanemap::Error for a write to the temporary that failed: the output's own name and why,
    /// as the system said it (`err`, an errno; 0 when a stream does not say), e.g. "cannot write
    /// 'OUT.csv': No space left on device". A disk that is full says so whatever `err` is.
    [[noreturn]] void fail_write(int err) const;

private:
    std::string path_;
    std::string temp_;
    bool committed_ = false;
};

} // namespace lanemap
