// Survey CSV reader (docs/cli.md "Survey CSV (input)" and "Well parameters").
#pragma once

#include "eou/error.hpp"
#include "eou/survey.hpp"

#include <fstream>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace eou::io {

enum class DepthUnit { Metre, Foot, UsFoot };

// What a streaming reader does with a bad row: Collect (batch: check the rest, report up to 20
// errors together at the end, deliver nothing after the first), Stop (throw at the first bad
// row, for a live stream that has no end to wait for) or Skip (tell `skipped` and go on with
// the next row; the bad row is not delivered and the next row is checked against the last
// good one).
enum class RowErrorPolicy { Collect, Stop, Skip };

struct SurveyReadOptions {
    std::optional<DepthUnit> depth_unit;              // --depth-unit (overrides the file)
    std::optional<AzimuthReference> azimuth_reference; // --azimuth-reference
    RowErrorPolicy row_errors = RowErrorPolicy::Collect;
    std::function<void(const InputError&)> skipped; // RowErrorPolicy::Skip
};

struct SurveyReadResult {
    Survey survey;
    DepthUnit depth_unit = DepthUnit::Metre; // unit the file's depths were in
    std::vector<std::string> warnings;       // e.g. ignored columns
};

// Streaming reader: the constructor reads the metadata and the header row; read() then
// delivers the stations in chunks, so a survey of any length is read in O(chunk) memory.
// Errors: up to 20 bad rows are collected; read() throws InputErrors with all of them once 20
// are found or the input ends (rows after the first error are checked, not delivered).
class SurveyCsvReader {
public:
    SurveyCsvReader(std::istream& in, std::string name, const SurveyReadOptions& options = {});
    // From a byte source read as it comes: each row is parsed as
    // soon as its line is complete (eou run --follow).
    // read_some(dst, n): up to n bytes stored at dst, how many returned (at least 1 unless the
    // input has ended, 0 at the end), the type of io::LineReader::ReadSome.
    using ReadSome = std::function<std::size_t(char* dst, std::size_t n)>;
    SurveyCsvReader(ReadSome read_some, std::string name,
                    const SurveyReadOptions& options = {});
    ~SurveyCsvReader();
    SurveyCsvReader(const SurveyCsvReader&) = delete;
    SurveyCsvReader& operator=(const SurveyCsvReader&) = delete;

    // Source name, metadata (grows with '# key: value' lines met while reading), parameters
    // and azimuth reference; no stations.
    const Survey& header() const;
    DepthUnit depth_unit() const;
    const std::vector<std::string>& warnings() const;

    // Appends up to `max_stations` stations to the arrays of `out` (md, inc, azi, tvd, time_s,
    // line); returns the number appended. 0 means the input is exhausted.
    std::size_t read(Survey& out, std::size_t max_stations);
    bool done() const;
    std::size_t stations_read() const;
    // True when a complete line is buffered, so that read() of one more station needs no more
    // input (unless that line is a comment or a bad row). A followed run reads what has
    // arrived, then computes, instead of waiting.
    bool line_ready() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Opens PATH ("-": `stdin_stream`) for a SurveyCsvReader; throws InputError when it cannot.
class SurveyCsvFile {
public:
    SurveyCsvFile(const std::string& path, std::istream& stdin_stream,
                  const SurveyReadOptions& options = {});
    SurveyCsvReader& reader() { return *reader_; }
    // Share of a regular file read so far, in [0, 1]; negative for stdin or when unknown.
    double fraction_read();

private:
    std::ifstream file_;
    double size_ = -1;
    std::unique_ptr<SurveyCsvReader> reader_;
};

// Reads the whole file, collects up to 20 row errors and throws InputErrors with all of them.
SurveyReadResult read_survey_csv(std::istream& in, const std::string& name,
                                 const SurveyReadOptions& options = {});
SurveyReadResult read_survey_csv_file(const std::string& path, std::istream& stdin_stream,
                                      const SurveyReadOptions& options = {});

// What eou wrote, from a table's first line "# eou VERSION COMMAND" (e.g. "run", "batch",
// "batch summary", "compare", "survey from ..."); nullopt when the line is not one eou writes.
// Station tables of `eou run` and `eou batch` are read as surveys (md, inc, azi, tvd; the
// computed columns are ignored), `eou survey` output is a survey; other eou tables are refused
// by name (docs/cli.md "Survey CSV").
std::optional<std::string> eou_table_command(std::string_view first_line);
bool eou_station_table(const std::string& command); // run, batch or survey output

double depth_unit_factor(DepthUnit u); // metres per unit
std::string depth_unit_name(DepthUnit u);
std::optional<DepthUnit> parse_depth_unit(const std::string& s);
std::optional<AzimuthReference> parse_azimuth_reference(const std::string& s);

} // namespace eou::io
