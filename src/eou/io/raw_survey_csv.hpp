// Reader of raw tool logs (docs/raw-survey.md §1): `# key: value` metadata, a header with `md`
// and sensor columns whose unit is in the name, one row per station.
#pragma once

#include "eou/raw_survey.hpp"

#include <cstddef>
#include <functional>
#include <istream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace eou::io {

struct RawReading {
    double md = 0;      // m
    Vec3 g{}, b{}, w{}; // m/s², nT, rad/h -- as read (tool axes, before --axes)
    double time_s = 0;
    int line = 0;
};

struct RawSurveyLog {
    std::string source;
    std::vector<std::pair<std::string, std::string>> metadata; // every '# key: value', in order
    bool has_b = false, has_w = false, has_time = false;
    std::vector<RawReading> readings;
};

// Columns: md | md_m | md_ft; gx/gy/gz with _mps2, _g (9.80665 m/s²) or _mg; optional
// bx/by/bz with _nT or _uT; optional wx/wy/wz with _dps or _degph; optional time_s.
// Each triad complete and with one unit. Throws InputErrors (file:line:col, up to 20) for an
// unknown or unit-less column, a missing axis, a bad or non-finite number, |g| = 0, b = 0,
// MD not increasing.
RawSurveyLog read_raw_survey_csv(std::istream& in, const std::string& name);

// The same log read one station at a time. The constructor reads the metadata and the header
// (throws InputErrors for a bad header); next() gives the next good reading, false at the end.
// From a stream, errors are collected as read_raw_survey_csv does (thrown together at the end,
// or at 20). From a byte source read as it comes (eou survey --follow; read_some(dst, n) stores
// up to n bytes and returns how many, at least 1 unless the input has ended, 0 at the end),
// each reading is given as soon as its line is complete and the first bad row throws.
class RawSurveyReader {
public:
    using ReadSome = std::function<std::size_t(char* dst, std::size_t n)>;
    RawSurveyReader(std::istream& in, const std::string& name);
    RawSurveyReader(ReadSome read_some, const std::string& name);
    // Reading `in`, which the reader owns.
    RawSurveyReader(std::unique_ptr<std::istream> in, const std::string& name);
    ~RawSurveyReader();
    RawSurveyReader(const RawSurveyReader&) = delete;
    RawSurveyReader& operator=(const RawSurveyReader&) = delete;
    const RawSurveyLog& header() const; // source, metadata, has_*; no readings
    bool next(RawReading& r);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};
// A reader of the log at PATH ("-": `stdin_stream`, named <stdin>) for eou survey, which
// writes each station as it is read (constant memory). Throws InputError when the file cannot
// be opened, and the constructor's InputErrors for a bad header.
std::unique_ptr<RawSurveyReader> open_raw_survey_csv(const std::string& path,
                                                     std::istream& stdin_stream);

} // namespace eou::io
