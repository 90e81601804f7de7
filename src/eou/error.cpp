#include "eou/error.hpp"

namespace eou {

std::string format_location(const SourceLocation& where) {
    std::string out = where.file;
    if (where.line > 0) {
        out += ':' + std::to_string(where.line);
        if (where.column > 0) out += ':' + std::to_string(where.column);
    }
    return out;
}

namespace {
std::string join_message(const SourceLocation& where, const std::string& message) {
    std::string loc = format_location(where);
    return loc.empty() ? message : loc + ": " + message;
}

std::string join_all(const std::vector<InputError>& errors) {
    std::string out;
    for (const auto& e : errors) {
        if (!out.empty()) out += '\n';
        out += e.what();
    }
    return out;
}
} // namespace

InputError::InputError(SourceLocation where, std::string message)
    : Error(join_message(where, message)), where_(std::move(where)), message_(std::move(message)) {}

InputErrors::InputErrors(std::vector<InputError> errors)
    : Error(join_all(errors)), errors_(std::move(errors)) {}

void throw_if_errors(std::vector<InputError>& errors) {
    if (errors.size() == 1) throw errors.front();
    if (!errors.empty()) throw InputErrors(std::move(errors));
}

} // namespace eou
