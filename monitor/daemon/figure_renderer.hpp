#pragma once
// Renders a robot's figures with gnuplot in a child process, so the monitor's loop never waits
// for it: render() writes the script and starts gnuplot unless the previous run is still going;
// finish() waits for the running one (at exit).

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "hk/common/atomic_file.hpp"
#include "hk/monitor/figure_script.hpp"

extern char** environ;

namespace hk::monitor {

class FigureRenderer {
 public:
  explicit FigureRenderer(std::string log_prefix) : log_prefix_(std::move(log_prefix)) {}
  ~FigureRenderer() { finish(); }
  FigureRenderer(const FigureRenderer&) = delete;
  FigureRenderer& operator=(const FigureRenderer&) = delete;

  // Returns false when gnuplot is still busy with the previous figures (nothing started).
  bool render(const FigureInputs& in) {
    if (busy()) return false;
    const std::string script = in.dir + "/figures.gp";
    hk::common::write_file_atomically(script, figure_script(in));
    const std::string log = in.dir + "/figures.log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    char* argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(script.c_str()), nullptr};
    const int rc = posix_spawnp(&child_, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      child_ = 0;
      if (!warned_) {
        std::fprintf(stderr, "%s: cannot start gnuplot (%s): no figures\n", log_prefix_.c_str(),
                     std::strerror(rc));
        warned_ = true;
      }
      return false;
    }
    log_path_ = log;
    return true;
  }

  // Waits for a running gnuplot; false if it failed.
  bool finish() {
    if (child_ == 0) return ok_;
    int status = 0;
    while (waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = 0;
    note(status);
    return ok_;
  }

 private:
  bool busy() {
    if (child_ == 0) return false;
    int status = 0;
    if (waitpid(child_, &status, WNOHANG) == 0) return true;
    child_ = 0;
    note(status);
    return false;
  }

  void note(int status) {
    ok_ = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok_ && !warned_) {
      std::fprintf(stderr, "%s: gnuplot failed, see %s\n", log_prefix_.c_str(), log_path_.c_str());
      warned_ = true;
    }
  }

  std::string log_prefix_;
  std::string log_path_;
  pid_t child_ = 0;
  bool ok_ = true;
  bool warned_ = false;
};

}  // namespace hk::monitor
