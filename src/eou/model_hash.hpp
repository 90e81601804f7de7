// Content hash of a resolved tool model, stable across file formats (YAML, JSON, IPM).
//
// What is hashed: the canonical text of everything that changes the computed covariance and
// nothing else. Per term, in model order: code, weighting (built-in name, or the three
// formulas and the singular block in canonical form: lower case, no whitespace, aliases
// mapped to one spelling: tmd->md, btotal/mtot->bfield, g/gtot->gfield, latitude->lat,
// azprev->aztprev, erot->earthrate, azi->az, sqr->sqrt), recurrence type/factor, magnitude in
// internal units, propagation letter, active inclination gate, carry, enabled,
// replaced_by_filter. Model parameters: inclination gates, vertical limit, first-station
// rule, XCL parameters, L_min, noise reduction factor, earth rate, the model's well
// parameters and the gyro block. Numbers are written with 12 significant digits so that the
// same value reached through different unit conversions (deg -> rad) hashes alike.
// NOT hashed: ids, names, descriptions, revision, source, file name, the unit a magnitude was
// written in, datasheet references (their resolved values are hashed).
// Hash: SHA-256 of that text ("eou-sha256-canonical-1"), lower-case hex.
#pragma once

#include "eou/model.hpp"

#include <iosfwd>
#include <string>

namespace eou {

std::string sha256_hex(const std::string& data);
// The same hash of everything `in` delivers, read in blocks (a file of any size is never held).
std::string sha256_hex(std::istream& in);
std::string canonical_formula(const std::string& text);
std::string canonical_term_text(const ErrorTerm& t);
std::string canonical_model_text(const ToolModel& m);
std::string model_hash(const ToolModel& m); // sha256_hex(canonical_model_text(m))

} // namespace eou
