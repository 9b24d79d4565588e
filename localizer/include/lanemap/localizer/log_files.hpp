#pragma once
// Reading the folders of a drive, shared by the log reader (drive_log.cpp) and the KITTI importer (in
// the tools library): a
// stream's files in name order, and a timestamps file's lines.
#include <filesystem>
#include <string>
#include <vector>

namespace lanemap::loc::detail {

/// The regular files (links followed) of `dir` with extension `ext` (".png"), in name order. InputError
/// "WHO: 'DIR' is missing (WHY)" when the folder is not there.
std::vector<std::filesystem::path> stream_files(const std::filesystem::path& dir, const std::string& ext, const std::string& who,
                                                const std::string& why = "");

/// The non-empty lines of a text file (a timestamps.txt), unparsed. InputError "WHO: cannot read 'PATH'".
std::vector<std::string> nonempty_lines(const std::filesystem::path& path, const std::string& who);

} // namespace lanemap::loc::detail
