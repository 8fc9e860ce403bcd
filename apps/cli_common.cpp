#include "cli_common.h"

#include "meshdenoise/errors.h"
#include "meshdenoise_tools/progress_line.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <variant>

namespace meshdenoise::cli {

void add_estimate_fields(JsonObject& j, const MeshEstimate* e) {
  for (const EstimateField& f : kEstimateFields) {
    if (!e) j.add_null(f.key);
    else std::visit([&](auto member) { j.add(f.key, e->*member); }, f.member);
  }
}

void print_json(const JsonObject& object) { std::cout << object.str() << std::endl; }

// ------------------------------------------------------------------------------------ progress

namespace {
constexpr double kTtyDelay = 0.5;      // seconds before the TTY line appears
constexpr double kTtyInterval = 0.1;   // minimum seconds between redraws
constexpr double kLogDelay = 2.0;      // seconds before a non-TTY line is worth printing
constexpr double kLogInterval = 10.0;  // minimum seconds between non-TTY lines of one stage
constexpr int kLogMaxLines = 5;
}  // namespace

ProgressDisplay::ProgressDisplay(bool enabled)
    : enabled_(enabled), tty_(enabled && ::isatty(STDERR_FILENO) == 1), start_(Clock::now()),
      last_draw_(start_), first_report_(start_) {}

ProgressDisplay::~ProgressDisplay() { finish(); }

ProgressCallback ProgressDisplay::callback() {
  if (!enabled_) return {};
  return [this](const Progress& progress) {
    try {
      update(progress);
    } catch (...) {
      // A failing progress display must never abort a computation.
    }
  };
}

void ProgressDisplay::update(const Progress& p) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  const bool new_stage = p.stage != last_stage_;
  // The rate of a stage is taken from its first report on: the first iteration also carries
  // the stage's set-up (operator, factorisation), which the later ones do not repeat.
  if (p.stage != current_stage_) {
    current_stage_ = std::string(p.stage);
    first_report_ = now;
    first_iteration_ = p.iteration;
  }
  const double per_iteration =
      p.iteration > first_iteration_
          ? std::chrono::duration<double>(now - first_report_).count() /
                (p.iteration - first_iteration_)
          : -1.0;
  const std::string text = "meshdenoise: " + tools::progress_line(p, elapsed, per_iteration);
  if (tty_) {
    if (elapsed < kTtyDelay) return;
    if (!new_stage && since_draw < kTtyInterval && p.iteration != p.max_iterations) return;
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
    line_open_ = true;
  } else {
    if (elapsed < kLogDelay || lines_printed_ >= kLogMaxLines) return;
    if (!new_stage && since_draw < kLogInterval) return;
    std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
    ++lines_printed_;
  }
  last_stage_ = std::string(p.stage);
  last_draw_ = now;
}

void ProgressDisplay::finish() {
  if (line_open_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    line_open_ = false;
  }
  enabled_ = false;
}

// ------------------------------------------------------------------------------------- helpers

namespace {
constexpr int kDeferred[3] = {SIGINT, SIGTERM, SIGHUP};
volatile std::sig_atomic_t deferred_signal = 0;
extern "C" void note_signal(int signal) { deferred_signal = signal; }
}  // namespace

SignalsHeld::SignalsHeld() {
  deferred_signal = 0;
  struct sigaction note {};
  note.sa_handler = note_signal;
  note.sa_flags = SA_RESTART;  // the writer's system calls go on
  sigemptyset(&note.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(kDeferred[i], &note, &previous_[i]);
}

SignalsHeld::~SignalsHeld() {
  for (int i = 0; i < 3; ++i) sigaction(kDeferred[i], &previous_[i], nullptr);
  if (deferred_signal != 0) std::raise(deferred_signal);
}

void check_output_extension(const std::string& path, std::string_view option) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") {
    throw UsageError(std::string(option) + " '" + path +
                     "': unknown mesh file extension (use .obj, .off, .ply or .stl)");
  }
  // Fail before the work, not after it: the folder must exist and the path must not be one.
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw IoError(path + ": cannot write: folder '" + parent.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw IoError(path + ": cannot write: it is a directory");
}

void print_warnings(const std::string& input, const std::vector<std::string>& notes) {
  for (const std::string& n : notes) std::cerr << "meshdenoise: warning: " << input << ": " << n << "\n";
  std::cerr << std::flush;
}

void print_dropped(const std::string& output, const std::vector<std::string>& dropped) {
  for (const std::string& d : dropped)
    std::cerr << "meshdenoise: warning: " << output << ": dropped: " << d << "\n";
  std::cerr << std::flush;
}

void validate_as_usage(const std::function<void()>& check) {
  try {
    check();
  } catch (const InvalidParameterError& e) {
    throw UsageError(std::string("invalid option value: ") + e.what());
  }
}

}  // namespace meshdenoise::cli
