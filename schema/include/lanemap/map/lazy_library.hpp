#pragma once
// A shared library opened on first use (dlopen) rather than linked: for the heavy ones only some
// commands need (GDAL, OpenCV's image codecs), whose loading would otherwise cost every start.
#include <string>

namespace lanemap {

/// Opens the library `soname` for the life of the process, its symbols global as if linked. Throws
/// lanemap::Error naming it, what needs it (`needed_for`, e.g. "GeoPackages and vector files"), the
/// loader's message and the Debian package that holds it.
void* open_library(const char* soname, const char* needed_for, const char* package);

/// The address of `symbol` in a library open_library opened; throws lanemap::Error naming `what`
/// (as the user would know it) when the library lacks it: not the one lanemap was built against.
void* library_symbol(void* library, const char* soname, const char* symbol, const char* what);

} // namespace lanemap
