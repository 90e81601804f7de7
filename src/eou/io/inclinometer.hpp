// Inclinometer log readers: `survey`, `displacement` and `a0a180` logs, read to their rows
// (LogReadings) and desurveyed to a Survey with eou/inclinometer.hpp (the mathematics, its
// notation and units). docs/inclinometer.md.
#pragma once

#include "eou/inclinometer.hpp"
#include "eou/survey.hpp"

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace eou::io {

using eou::ChecksumStats;
using eou::InclinometerLog;
using eou::LogFormat;
using eou::ProbeOptions;
using eou::ProbeUnits;
using eou::ReadingDepth;
using eou::ReadingFlag;

std::string log_format_name(LogFormat f);           // "survey", "displacement", "a0a180"
std::optional<LogFormat> parse_log_format(const std::string& s); // any case

struct LogReadOptions : ProbeOptions {
    std::optional<LogFormat> format;  // --input-format (otherwise detected from the header row)
};

// A log read to its rows, not yet desurveyed.
struct LogReadings {
    LogFormat format = LogFormat::Survey;
    std::string hole, date;           // as InclinometerLog
    // A survey-format log's survey (and warnings); for the others the source, metadata and
    // parameters, without stations.
    Survey survey;
    std::vector<std::string> warnings;
    DisplacementReadings displacement; // format displacement
    ProbeReadings probe;               // format a0a180
};

// Reads a log's rows, in file order, without judging them beyond what reading needs (sorting,
// repeated depths and tilts are the desurvey's). Throws InputError(s) for a log that cannot be
// read (no header row, an unknown format, missing columns, up to 20 rows that do not parse) and
// Error for probe options that check_probe_options refuses.
LogReadings read_log_readings(std::istream& in, const std::string& name, const LogReadOptions& options = {});
LogReadings read_log_readings_file(const std::string& path, const LogReadOptions& options = {});

// The stations of a log read (desurvey_displacement or desurvey_a0a180; a survey-format log is
// returned as read). read_inclinometer_log does both steps and reports the rows that do not
// parse together with the desurvey's errors; read_log_readings throws them first.
InclinometerLog desurvey_log(LogReadings&& r, const ProbeOptions& options);

// Reads a whole log; collects up to 20 row errors and throws InputErrors with all of them.
InclinometerLog read_inclinometer_log(std::istream& in, const std::string& name,
                                      const LogReadOptions& options = {});
InclinometerLog read_inclinometer_log_file(const std::string& path,
                                           const LogReadOptions& options = {});

// Only the '# key: value' lines at the top and the header row: hole ID and format, cheap
// (for grouping a batch before the full read). Throws InputError when unreadable.
struct LogHead {
    std::string hole, date;
};
LogHead read_log_head(const std::string& path);

} // namespace eou::io
