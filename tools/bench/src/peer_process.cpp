// Peers in other processes. Open3D and VTK: one long-lived peer_driver.py per worker thread and
// tool (the import costs seconds; the driver times the filter call itself). MeshLab: one
// meshlabserver under xvfb-run per run, timed from here, minus the fastest of three load-and-save
// runs of the same input (cached in the input's scratch folder). Exchange files are binary PLY.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise_bench/peers.h"
#include "meshdenoise_tools/common.h"

extern char** environ;

namespace meshdenoise::tools::bench {

namespace fs = std::filesystem;

namespace {

// Spawns argv with stdin/stdout as given (-1: inherit). Throws Error when it cannot start.
pid_t spawn(const std::vector<std::string>& argv, int in, int out, int err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (in >= 0) posix_spawn_file_actions_adddup2(&actions, in, 0);
  if (out >= 0) posix_spawn_file_actions_adddup2(&actions, out, 1);
  if (err >= 0) posix_spawn_file_actions_adddup2(&actions, err, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start '" + argv[0] + "': " + std::strerror(rc));
  return pid;
}

// Waits for pid; cpu (optional) receives the user + system seconds of it and its waited-for
// descendants.
int wait_for(pid_t pid, double* cpu = nullptr) {
  int status = 0;
  rusage ru{};
  while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  if (cpu)
    *cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string unique_suffix() {
  static std::atomic<unsigned long> counter{0};
  std::ostringstream s;
  s << getpid() << "-" << std::this_thread::get_id() << "-" << counter++;
  return s.str();
}

std::string input_ply(const TriMesh& noisy, const std::string& scratch) {
  fs::create_directories(scratch);
  const std::string path = (fs::path(scratch) / "input.ply").string();
  if (!fs::exists(path)) write_mesh(path, noisy, WriteOptions{.binary = true});  // atomic
  return path;
}

PeerRun read_result(const std::string& path) {
  TriMesh m = read_mesh(path);
  std::error_code ec;
  fs::remove(path, ec);
  PeerRun r;
  r.V = std::move(m.V);
  r.F = std::move(m.F);
  return r;
}

// A peer_driver.py serving one tool, alive as long as its worker thread.
class Driver {
 public:
  explicit Driver(const std::string& tool) {
    std::signal(SIGPIPE, SIG_IGN);  // a driver that died must not take the benchmark with it
    int to[2], from[2];
    if (pipe2(to, O_CLOEXEC) != 0 || pipe2(from, O_CLOEXEC) != 0) throw Error("pipe failed");
    pid_ = spawn({peer_python(), (fs::path(peers_dir()) / "peer_driver.py").string(), "serve", tool},
                 to[0], from[1], -1);
    close(to[0]);
    close(from[1]);
    to_ = fdopen(to[1], "w");
    from_ = fdopen(from[0], "r");
  }
  ~Driver() {
    std::fclose(to_);  // EOF: the driver's loop ends
    wait_for(pid_);
    std::fclose(from_);
  }
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  std::string request(const std::string& line) {
    if (std::fputs((line + "\n").c_str(), to_) < 0 || std::fflush(to_) != 0)
      throw Error("the peer driver exited");
    std::string answer;
    for (int c; (c = std::fgetc(from_)) != EOF && c != '\n';) answer += static_cast<char>(c);
    if (answer.empty()) throw Error("the peer driver exited without an answer");
    return answer;
  }

 private:
  pid_t pid_ = 0;
  FILE *to_ = nullptr, *from_ = nullptr;
};

PeerRun run_python(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy,
                   const std::string& scratch) {
  thread_local std::map<std::string, std::unique_ptr<Driver>> drivers;
  auto& driver = drivers[peer.tool];
  if (!driver) driver = std::make_unique<Driver>(peer.tool);
  const std::string in = input_ply(noisy, scratch);
  const std::string out = (fs::path(scratch) / ("out-" + unique_suffix() + ".ply")).string();
  std::string line = std::string(peer.name) + "\t" + in + "\t" + out;
  for (const auto& [k, v] : parameters) line += "\t" + k + "=" + v;
  std::string answer;
  try {
    answer = driver->request(line);
  } catch (...) {
    driver.reset();  // start a fresh one for the next run
    throw;
  }
  if (answer.rfind("ok ", 0) != 0)
    throw Error("peer " + std::string(peer.name) + ": " +
                (answer.rfind("error ", 0) == 0 ? answer.substr(6) : answer));
  PeerRun r = read_result(out);
  std::istringstream times(answer.substr(3));
  if (!(times >> r.seconds >> r.cpu_seconds))
    throw Error("peer " + std::string(peer.name) + ": bad answer '" + answer + "'");
  return r;
}

struct Times {
  double wall = 0, cpu = 0;
};

// One meshlabserver run: its wall and CPU time. Throws Error naming the log on failure.
Times meshlabserver(const std::string& in, const std::string& out, const std::string& script,
                    const std::string& log) {
  std::vector<std::string> argv = {"xvfb-run", "-a", "meshlabserver", "-i", in, "-o", out};
  if (!script.empty()) argv.insert(argv.end(), {"-s", script});
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot write '" + log + "'");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn(argv, -1, fd, fd);
  Times t;
  const int rc = wait_for(pid, &t.cpu);
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  close(fd);
  if (rc != 0 || !fs::exists(out))
    throw Error("meshlabserver failed (exit " + std::to_string(rc) + "), log '" + log + "'");
  return t;
}

PeerRun run_meshlab(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy,
                    const std::string& scratch) {
  // One meshlabserver at a time: xvfb-run -a races for display numbers, and the subtraction
  // below wants an otherwise quiet process.
  static std::mutex serial;
  std::lock_guard<std::mutex> lock(serial);
  const std::string in = input_ply(noisy, scratch);
  const fs::path dir(scratch);
  const std::string tag = unique_suffix();
  const std::string log = (dir / ("meshlab-" + tag + ".log")).string();

  const fs::path baseline_file = dir / "meshlab-baseline.txt";
  Times baseline{-1, -1};
  if (std::ifstream b(baseline_file); b) b >> baseline.wall >> baseline.cpu;
  if (!(baseline.wall >= 0 && baseline.cpu >= 0)) {
    for (int i = 0; i < 3; ++i) {
      const std::string copy = (dir / ("baseline-" + tag + ".ply")).string();
      const Times s = meshlabserver(in, copy, "", log);
      fs::remove(copy);
      baseline.wall = i == 0 ? s.wall : std::min(baseline.wall, s.wall);
      baseline.cpu = i == 0 ? s.cpu : std::min(baseline.cpu, s.cpu);
    }
    std::ofstream(baseline_file) << fmt(baseline.wall, 17) << " " << fmt(baseline.cpu, 17) << "\n";
  }

  const bool twostep = std::string(peer.name) == "meshlab-twostep";
  std::ostringstream mlx;
  mlx << "<!DOCTYPE FilterScript>\n<FilterScript>\n <filter name=\""
      << (twostep ? "TwoStep Smooth" : "Taubin Smooth") << "\">\n";
  std::map<std::string, std::string> value(parameters.begin(), parameters.end());
  for (const PeerParameter& p : peer.parameters)
    mlx << "  <Param type=\"" << (p.integer ? "RichInt" : "RichFloat") << "\" name=\"" << p.native
        << "\" value=\"" << value.at(p.name) << "\"/>\n";
  mlx << "  <Param type=\"RichBool\" name=\"Selected\" value=\"false\"/>\n </filter>\n</FilterScript>\n";
  const std::string script = (dir / ("meshlab-" + tag + ".mlx")).string();
  std::ofstream(script) << mlx.str();
  const std::string out = (dir / ("out-" + tag + ".ply")).string();
  const Times total = meshlabserver(in, out, script, log);
  PeerRun r = read_result(out);
  r.seconds = std::max(0.0, total.wall - baseline.wall);
  r.cpu_seconds = std::max(0.0, total.cpu - baseline.cpu);
  std::error_code ec;
  fs::remove(script, ec);
  fs::remove(log, ec);
  return r;
}

}  // namespace

PeerRun run_process_peer(const PeerInfo& peer, const Params& parameters, const TriMesh& noisy,
                         const std::string& scratch) {
  const std::string tool = peer.tool;
  if (tool == "open3d" || tool == "vtk") return run_python(peer, parameters, noisy, scratch);
  if (tool == "meshlab") return run_meshlab(peer, parameters, noisy, scratch);
  throw Error("peer " + std::string(peer.name) + ": no runner for tool '" + tool + "'");
}

}  // namespace meshdenoise::tools::bench
