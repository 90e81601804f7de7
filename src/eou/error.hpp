// Exception hierarchy of the eou library (style.md "Errors").
// The library never prints or exits: every failure is one of these, mapped to an exit code by
// the CLI (docs/cli.md): InternalError -> 3 (a bug, with a request to report it); every other
// Error (InputError, InputErrors, ModelError, NumericError, OutputError, a bad option) -> 2;
// an exception that is not an Error (a bug too) -> 3.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace eou {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Where in an input file something is wrong. line/column are 1-based; 0 = unknown.
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;
    std::string field;
};

// "file:line:col: message" (parts that are unknown are left out).
std::string format_location(const SourceLocation& where);

// Bad user input: a file that cannot be read or parsed, a value out of range.
class InputError : public Error {
public:
    InputError(SourceLocation where, std::string message);
    const SourceLocation& where() const { return where_; }
    const std::string& message() const { return message_; }

private:
    SourceLocation where_;
    std::string message_;
};

// Several input errors found in one pass (e.g. up to ~20 bad rows of a CSV).
class InputErrors : public Error {
public:
    explicit InputErrors(std::vector<InputError> errors);
    const std::vector<InputError>& errors() const { return errors_; }

private:
    std::vector<InputError> errors_;
};

// An IPM that is well-formed but cannot be used (missing parameter, wrong unit dimension).
class ModelError : public Error {
public:
    using Error::Error;
};

// A computation that would produce a non-finite or meaningless number.
class NumericError : public Error {
public:
    using Error::Error;
};

// Throws what a reader collected: nothing when `errors` is empty, the InputError itself when
// there is one, else InputErrors with them all.
void throw_if_errors(std::vector<InputError>& errors);

// An output that could not be written (disk full, file-size limit, permissions): a resource
// problem of the run, not of one input, so batch jobs stop on it instead of skipping a hole.
class OutputError : public Error {
public:
    using Error::Error;
};

// A broken invariant inside eou: a bug, never the user's input (the CLI exits 3 and asks for a
// report). Throw it where the code would otherwise say "internal: ...".
class InternalError : public Error {
public:
    using Error::Error;
};

} // namespace eou
