// Shared pieces of the meshdenoise command-line tool: subcommand registration, JSON output,
// the progress display on stderr, usage errors and small formatting helpers.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/progress.h"

namespace meshdenoise::cli {

/// Version printed by `meshdenoise --version` (the CMake project version when defined).
std::string version();

/// A usage error found after parsing (an option that does not apply to the chosen method, an
/// output path with an unknown extension, ...). Exit code 2, like a CLI11 parse error.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes: 0 success, 1 runtime error (I/O, invalid mesh, mismatch), 2 usage error.
inline constexpr int kExitRuntimeError = 1;
inline constexpr int kExitUsageError = 2;

/// A registered subcommand: its CLI11 app and what to run once it has been parsed. run()
/// returns the exit code and may throw meshdenoise::Error or UsageError.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command register_denoise(CLI::App& parent);
Command register_noise(CLI::App& parent);
Command register_eval(CLI::App& parent);
Command register_info(CLI::App& parent);
Command register_demo(CLI::App& parent);
Command register_methods(CLI::App& parent);

/// One JSON object, members in insertion order. Strings are escaped; doubles are printed with 17
/// significant digits (round-trip exact); NaN and infinities become null.
class JsonObject {
 public:
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, int value);
  JsonObject& add(std::string_view key, std::uint64_t value);
  JsonObject& add(std::string_view key, bool value);
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
  JsonObject& add(std::string_view key, const std::string& value) { return add(key, std::string_view(value)); }
  /// null when the value is empty (a parameter that does not apply).
  JsonObject& add(std::string_view key, const std::optional<double>& value);
  JsonObject& add(std::string_view key, const JsonObject& value);
  JsonObject& add_null(std::string_view key);
  /// The object on one line, without a trailing newline.
  std::string str() const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;  // key, encoded value
};

std::string json_escape(std::string_view text);  ///< quoted JSON string
std::string json_number(double value);           ///< 17 significant digits, or null

/// Prints the object and a newline on stdout and flushes.
void print_json(const JsonObject& object);

/// Progress on stderr from the library's ProgressCallback. Disabled: prints nothing. On a TTY: one
/// self-overwriting line, drawn only once the run has lasted a moment and redrawn at most ten
/// times a second, erased at the end. Otherwise (a log file, a pipe): at most a few lines, only
/// for runs lasting more than a couple of seconds. Never throws into the library.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool enabled);
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  /// The callback to pass to the library; valid while this object lives.
  ProgressCallback callback();
  /// Erases the TTY line; later callbacks print nothing.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  void update(const Progress& progress);

  bool enabled_ = false;
  bool tty_ = false;
  bool line_open_ = false;  // a TTY line is on screen
  int lines_printed_ = 0;   // non-TTY lines so far
  std::string last_stage_;
  Clock::time_point start_;
  Clock::time_point last_draw_;
};

/// Every parameter of the method by its JSON name (snake_name), null where it does not apply
/// (cli_parameters.cpp).
JsonObject method_parameters_json(const MethodOptions& options);

/// alpha, sigma, penalty where the method has them, and alpha_bbox = the paper-convention
/// (unit bounding-box diagonal) equivalent of alpha on (V, F).
struct MainParameters {
  std::optional<double> alpha, sigma, penalty, alpha_bbox;
};
MainParameters main_parameters(const MethodOptions& options, const Vertices& V, const Faces& F);

/// Seconds elapsed since start.
double seconds_since(std::chrono::steady_clock::time_point start);

/// Throws UsageError naming the path unless its extension is one write_mesh knows (obj, off, ply,
/// stl), so that a long run does not end in an unwritable output.
void check_output_extension(const std::string& path, std::string_view option = "-o");

/// Runs check() (a validate() of options built from the command line), turning its
/// InvalidParameterError into a UsageError: "invalid option value: <what the library says>".
void validate_as_usage(const std::function<void()>& check);

/// Compact number for human output and help text ("%.*g").
std::string fmt(double value, int digits = 4);

}  // namespace meshdenoise::cli
