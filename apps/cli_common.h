// CLI-only pieces of the meshdenoise command-line tool: subcommand registration, exit codes, the
// progress display on stderr and option checks. What the tools libraries share with the CLI
// (UsageError, JSON, fmt) is in tools/common; the names the subcommands use are imported here.
#pragma once

#include <CLI/CLI.hpp>
#include <signal.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/progress.h"
#include "meshdenoise_tools/common.h"
#include "meshdenoise_tools/json.h"

namespace meshdenoise::cli {

using tools::fmt;
using tools::json_escape;
using tools::seconds_since;
using tools::JsonObject;
using tools::method_parameters_json;
/// An option that does not apply to the chosen method, an output path with an unknown
/// extension, a bad manifest line, ...: exit code 2.
using tools::UsageError;
using tools::version;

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
Command register_batch(CLI::App& parent);
Command register_render(CLI::App& parent);
Command register_bench(CLI::App& parent);

/// Prints the object and a newline on stdout and flushes.
void print_json(const JsonObject& object);

/// Adds every kEstimateFields key of `e` to j (null values where e is null: nothing measured).
void add_estimate_fields(JsonObject& j, const MeshEstimate* e);

/// Progress on stderr from the library's ProgressCallback, as tools::progress_line (a bar, the
/// iteration, the time left in the stage at its rate since its first report). Disabled: prints nothing. On a TTY: one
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
  std::string last_stage_;     // stage of the last line drawn
  std::string current_stage_;  // stage of the last callback
  Clock::time_point start_;
  Clock::time_point last_draw_;
  Clock::time_point first_report_;  // current_stage_'s first callback
  int first_iteration_ = 0;          // and its iteration
};

/// Defers SIGINT, SIGTERM and SIGHUP while it lives (around writing an output file): a handler
/// (process-wide, so whichever thread receives it) notes the signal, and the guard's end raises
/// it again with the handler that was there before (the default: terminate). The file is then
/// complete and the writer's temporary file gone. During the computation the default action
/// applies at once and nothing has been written yet, so an interrupted run never leaves a
/// partial output.
class SignalsHeld {
 public:
  SignalsHeld();
  ~SignalsHeld();
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  struct sigaction previous_[3];
};

/// alpha, sigma, penalty where the method has them, and alpha_bbox = the paper-convention
/// (unit bounding-box diagonal) equivalent of alpha on (V, F).
struct MainParameters {
  std::optional<double> alpha, sigma, penalty, alpha_bbox;
};
MainParameters main_parameters(const MethodOptions& options, const Vertices& V, const Faces& F);

/// Throws UsageError naming the path unless its extension is one write_mesh knows (obj, off, ply,
/// stl), so that a long run does not end in an unwritable output.
void check_output_extension(const std::string& path, std::string_view option = "-o");

/// "meshdenoise: warning: IN: <note>" on stderr for each thing the reader did not keep.
void print_warnings(const std::string& input, const std::vector<std::string>& notes);
/// "meshdenoise: warning: OUT: dropped: <what>" on stderr for each thing the output format
/// could not hold (a lossy conversion is a warning, never silent, never an error).
void print_dropped(const std::string& output, const std::vector<std::string>& dropped);

/// Runs check() (a validate() of options built from the command line), turning its
/// InvalidParameterError into a UsageError: "invalid option value: <what the library says>".
void validate_as_usage(const std::function<void()>& check);

}  // namespace meshdenoise::cli
