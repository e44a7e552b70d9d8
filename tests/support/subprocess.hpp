#pragma once
// Runs the `omnipitch` binary (OMNIPITCH_CLI_BINARY) in a process of its own, in a given
// folder, under a memory limit and a hang guard: a crash or a hang is then an outcome a
// test checks, not the end of the test run.

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace omnipitch::test {

// gcc says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // ASan reserves terabytes of address space: no limit then
#elif defined(__has_feature)
constexpr bool kSanitized = __has_feature(address_sanitizer);
#else
constexpr bool kSanitized = false;
#endif
// A hang guard, not a timing: a case that runs this long has hung (the slowest case takes
// under a second in Release; the sanitizers make it ten times slower).
constexpr int kHangSeconds = kSanitized ? 120 : 30;
constexpr rlim_t kMemoryLimitBytes = 3ull << 30;

struct Outcome {
  int code = -1;  // exit status, or 128 + signal
  bool hung = false;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A run of the binary started by startBinary: its process and the folder of its stdin and
// stderr (beside its working folder).
struct Running {
  pid_t pid = -1;
  std::filesystem::path scratch;
};

// Starts the binary with `args` in `cwd`, stdin from `input`; stdout is dropped.
inline Running startBinary(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                           const std::string& input = "") {
  const std::filesystem::path scratch = cwd.parent_path() / (cwd.filename().string() + ".io");
  std::filesystem::create_directories(scratch);
  { std::ofstream(scratch / "stdin") << input; }
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(120);
    const int in = open((scratch / "stdin").c_str(), O_RDONLY);
    const int out = open("/dev/null", O_WRONLY);
    const int err = open((scratch / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) _exit(121);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    if (!kSanitized) {
      const rlimit memory{kMemoryLimitBytes, kMemoryLimitBytes};
      setrlimit(RLIMIT_AS, &memory);
    }
    std::vector<std::string> argv_s = {OMNIPITCH_CLI_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(122);
  }
  return {pid, scratch};
}

// Waits for a started run to end, killing it after `hang_seconds`.
inline Outcome finishBinary(const Running& run, int hang_seconds = kHangSeconds) {
  Outcome o;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(hang_seconds);
  while (waitpid(run.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(run.pid, SIGKILL);
      waitpid(run.pid, &status, 0);
      o.hung = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.err = slurp(run.scratch / "stderr");
  std::filesystem::remove_all(run.scratch);
  return o;
}

// Runs the binary with `args` in `cwd`, stdin from `input`; stdout is dropped.
inline Outcome runBinary(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                         const std::string& input) {
  return finishBinary(startBinary(args, cwd, input));
}

}  // namespace omnipitch::test
