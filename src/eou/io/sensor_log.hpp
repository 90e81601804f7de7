// Raw sensor logs (CSV) for `eou allan` / `eou calibrate`, and the datasheet YAML they emit
// (the shape `eou model from-datasheet` reads).
//
// Log CSV: header row; '#' lines are comments; ',' delimiter (';' or tab when the header uses
// it). One optional time column -- `time_s`, `t_s`, `time`, `t` (seconds), `time_ms` (ms) -- or
// sample column (`sample`, `index`, integer, step 1), and one column per axis with its unit in
// the name: `gz_dps`, `gx_radps`, `ax_mps2`, `ay_g`, `az_mg`, `thz_deg` (angle), `vx_mps`.
// Values stay in the column's unit; `to_si` converts to rad/s, rad, m/s2 or m/s.
#pragma once

#include "eou/for_each.hpp"

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace eou::io {

enum class LogQuantity {
    AngularRate,  // rate data ("frequency"): deg/s, rad/s
    Angle,        // integrated ("phase"): deg, rad
    Acceleration, // rate data: m/s2, g, mg
    Velocity,     // integrated: m/s
};

// True for the gyro-side quantities.
inline bool is_gyro(LogQuantity q) {
    return q == LogQuantity::AngularRate || q == LogQuantity::Angle;
}
// True for integrated ("phase") data.
inline bool is_integrated(LogQuantity q) {
    return q == LogQuantity::Angle || q == LogQuantity::Velocity;
}

struct LogUnit {
    std::string suffix; // as written in the column name: "dps"
    std::string label;  // for output: "deg/s"
    LogQuantity quantity;
    double to_si; // SI value = value * to_si
};

// Unit of a column name's suffix after the last '_' ("gz_dps" -> deg/s); nullopt when unknown.
std::optional<LogUnit> log_unit_of(const std::string &column_name);
// Accepted suffixes, for error messages.
std::string log_unit_suffixes();

struct LogColumn {
    std::string name; // full header name, "gz_dps"
    std::string axis; // name without the unit suffix, "gz"
    LogUnit unit;
    std::vector<double> values;
};

struct SensorLog {
    std::string path;
    double rate_hz = 0;      // samples per second (given or from the time column)
    std::string time_column; // empty when none
    std::vector<LogColumn> columns;
    std::int64_t rows = 0;
};

struct SensorLogOptions {
    std::vector<std::string> columns; // empty: every non-time column
    std::optional<double> rate_hz;    // required when the log has no time column
    // A time step more than this fraction away from 1/rate is a gap (or a duplicate).
    double gap_tolerance = 0.5;
    // Reserve one extra slot per column so the data can be integrated in place.
    bool reserve_extra = true;
    // The CSV rows are parsed in blocks of about `block_bytes` (cut at line ends; smaller when
    // 4 x `parallelism` blocks would exceed 8 MiB), 4 x `parallelism` blocks at a time (one when
    // parallelism is 1; parallelism above 16 counts as 16) through `for_each` (empty: in order on
    // the calling thread), which also reads the next blocks meanwhile; the values and the
    // errors are the same for any executor, parallelism and block size.
    ForEach for_each;
    unsigned parallelism = 1;
    std::size_t block_bytes = std::size_t{1} << 19;
};

// Reads and validates the whole log. Throws InputErrors (up to 20, with file:line:col) for bad
// rows: unparseable or non-finite numbers, missing fields, non-monotonic time, gaps; InputError
// for an unknown or missing column, unknown unit, rate mismatch or a log with no data.
SensorLog read_sensor_log(std::istream &in, const std::string &path, const SensorLogOptions &opt);
SensorLog read_sensor_log(const std::string &path, const SensorLogOptions &opt);

// Raw binary logs: little-endian samples of one type, channels interleaved (frame = one sample of
// every channel), no header; what data loggers write for long recordings.
enum class BinaryType { Float32, Float64, Int16, Int32 };
// "f32"/"float32", "f64"/"float64"/"double", "i16"/"int16", "i32"/"int32"; nullopt otherwise.
std::optional<BinaryType> parse_binary_type(const std::string &name);
std::size_t binary_type_size(BinaryType t);

struct BinaryLogOptions {
    BinaryType type = BinaryType::Float64;
    // Channel names with their unit suffix (gz_dps, ax_mps2), in the order of the frame.
    std::vector<std::string> channels;
    double scale = 1.0; // column value = raw sample * scale (e.g. LSB to deg/s)
    double rate_hz = 0; // > 0: the file has no time channel
    bool reserve_extra = true;
    // Windows of the file decoded, and the columns' pages allocated, through this executor
    // (empty: in order on the calling thread); the values and errors do not depend on it.
    ForEach for_each;
};

// Reads the whole file (memory-mapped in windows, so the mapping never holds more than a window
// of it resident). Throws InputError for a size that is not a whole number of frames, a channel
// without a unit, fewer than 2 frames, or a non-finite sample (with its frame index).
SensorLog read_binary_log(const std::string &path, const BinaryLogOptions &opt);

// ---- calibration recordings ------------------------------------------------------------------

// One row of a six-position / turn-table recording: which sensor, which axis is excited, the
// sign of the excitation, and the three sensor outputs (deg/s for gyro, g for accelerometer).
struct CalibrationSample {
    int line = 0;
    bool gyro = true;
    int axis = 0;  // 0 x, 1 y, 2 z
    int sign = +1; // +1 positive rotation / gravity along +axis, -1 opposite
    double out[3] = {0, 0, 0};
};

struct CalibrationLog {
    std::string path;
    std::optional<double> rate_dps;  // `# rate_dps: 720` header or column `rate_dps`
    std::optional<double> gravity_g; // `# gravity_g: 1`
    std::vector<CalibrationSample> samples;
};

// CSV with columns `sensor` (gyro|accel), `axis` (x|y|z), `direction` (+|-), `x`, `y`, `z`
// (units in the names allowed: `x_dps`, `x_g`). Several rows per (sensor, axis, direction) are
// averaged by the estimator. Throws InputErrors / InputError like read_sensor_log.
CalibrationLog read_calibration_log(std::istream &in, const std::string &path);
CalibrationLog read_calibration_log(const std::string &path);

// ---- datasheet YAML --------------------------------------------------------------------------

struct DatasheetValue {
    double value = 0;
    std::string unit; // a units.hpp spelling: "deg/sqrt(hr)", "deg/hr", "mg", "mrad", "ppm"
    std::string comment;
};

struct Datasheet {
    std::string name, vendor, source;
    // Keys in the order the contract lists them; absent values are omitted.
    std::optional<DatasheetValue> gyro_arw, gyro_bias_instability, gyro_rrw, gyro_bias,
        gyro_misalignment, gyro_scale_factor;
    std::optional<DatasheetValue> acc_vrw, acc_bias_instability, acc_bias, acc_misalignment,
        acc_scale_factor;
};

// `datasheet_format: 1` document (yaml-cpp emitter).
void write_datasheet(std::ostream &out, const Datasheet &d);

} // namespace eou::io
