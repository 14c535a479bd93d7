// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/figure_renderer.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "hk/common/atomic_file.hpp"
#include "hk/common/library_log.hpp"

extern char** environ;

namespace hk::monitor {

bool FigureRenderer::render(const FigureInputs& in) {
  return render_script(in.dir, "figures.gp", figure_script(), figure_arguments(in));
}

bool FigureRenderer::render_script(const std::string& dir, const std::string& file,
                                   const std::string& script,
                                   const std::vector<std::string>& arguments) {
  if (busy()) return false;
  hk::common::write_file_atomically(dir + "/" + file, script);
  std::vector<std::string> args = {"gnuplot", "-c", file};
  for (const auto& a : arguments) args.push_back(a);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  const std::string log = file.substr(0, file.rfind('.')) + ".log";  // figures.gp: figures.log
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc = posix_spawnp(&child_, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    child_ = 0;
    if (!warned_) {
      hk::common::library_log(hk::common::LogLevel::kWarning,
                              "%s: cannot start gnuplot (%s): no figures", log_prefix_.c_str(),
                              std::strerror(rc));
      warned_ = true;
    }
    return false;
  }
  log_path_ = dir + "/" + log;
  return true;
}

bool FigureRenderer::finish() {
  if (child_ == 0) return ok_;
  int status = 0;
  while (waitpid(child_, &status, 0) < 0 && errno == EINTR) {
  }
  child_ = 0;
  note(status);
  return ok_;
}

bool FigureRenderer::busy() {
  if (child_ == 0) return false;
  int status = 0;
  if (waitpid(child_, &status, WNOHANG) == 0) return true;
  child_ = 0;
  note(status);
  return false;
}

void FigureRenderer::note(int status) {
  ok_ = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok_ && !warned_) {
    hk::common::library_log(hk::common::LogLevel::kWarning, "%s: gnuplot failed, see %s",
                            log_prefix_.c_str(), log_path_.c_str());
    warned_ = true;
  }
}

}  // namespace hk::monitor
