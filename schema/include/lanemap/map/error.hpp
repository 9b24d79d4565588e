#pragma once
// Exceptions of the map library. Every error carries a one-line message that names the bad value;
// the CLI prints it as "lanemap: error: <message>".
#include <stdexcept>
#include <string>
#include <string_view>

namespace lanemap {

/// Base of all lanemap errors.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Bad user input: a missing or unreadable file, a malformed option value.
class InputError : public Error {
public:
    using Error::Error;
};

/// A SQLite/SpatiaLite failure, with the statement or file involved.
class DatabaseError : public Error {
public:
    using Error::Error;
};

/// An accelerator that failed or is missing (a CUDA call's error, with the call named).
class DeviceError : public Error {
public:
    using Error::Error;
};

/// Text from an input file made safe for a one-line message: control bytes (terminal escape
/// sequences, newlines) as \xNN, cut to `max` bytes with "..." after.
inline std::string printable(std::string_view text, std::size_t max = 80) {
    std::string out;
    for (std::size_t i = 0; i < text.size() && i < max; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c < 0x20 || c == 0x7f) {
            const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    if (text.size() > max) out += "...";
    return out;
}

/// A signal (SIGINT, SIGTERM, SIGHUP) ended the work; the CLI exits 130.
class Interrupted : public Error {
public:
    using Error::Error;
};

} // namespace lanemap
