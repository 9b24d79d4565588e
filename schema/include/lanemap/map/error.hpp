#pragma once
// Exceptions of the map library. Every error carries a one-line message that names the bad value;
// the CLI prints it as "lanemap: error: <message>".
#include <stdexcept>
#include <string>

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

} // namespace lanemap

namespace lanemap {

/// A signal (SIGINT, SIGTERM, SIGHUP) ended the work; the CLI exits 130.
class Interrupted : public Error {
public:
    using Error::Error;
};

} // namespace lanemap
