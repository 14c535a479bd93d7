// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "hk/common/atomic_file.hpp"

namespace {

std::string make_temp_dir() {
  char pattern[] = "/tmp/hk-atomic-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  REQUIRE(dir != nullptr);
  return dir;
}

void touch(const std::string& path) { hk::common::write_file_atomically(path, "partial"); }

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// The pid of a process that has exited (and been reaped): surely not running.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

int entries_in(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  int count = 0;
  while (const dirent* e = ::readdir(d)) {
    if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") ++count;
  }
  ::closedir(d);
  return count;
}

}  // namespace

TEST_CASE("AtomicWriteReplacesTheFileAndLeavesNoTemporary", "[common]") {
  const std::string dir = make_temp_dir();
  const std::string path = dir + "/state.json";
  hk::common::write_file_atomically(path, "first");
  hk::common::write_file_atomically(path, "second, longer");
  CHECK(hk::common::read_file(path) == "second, longer");
  CHECK(entries_in(dir) == 1);
  ::unlink(path.c_str());
  ::rmdir(dir.c_str());
}

TEST_CASE("AtomicWriteIntoAMissingDirectoryFailsWithThePath", "[common]") {
  try {
    hk::common::write_file_atomically("/nonexistent-hk-dir/state.json", "x");
    FAIL("expected an exception");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("/nonexistent-hk-dir/state.json"));
  }
}

TEST_CASE("ReadingAMissingFileNamesIt", "[common]") {
  CHECK_THROWS_WITH(hk::common::read_file("/nonexistent-hk-file"),
                    Catch::Contains("/nonexistent-hk-file"));
}

TEST_CASE("TemporariesOfDeadWritersAreRemovedAndNothingElse", "[common]") {
  const std::string dir = make_temp_dir();
  const std::string path = dir + "/checkpoint.json";
  const std::string dead = path + ".tmp." + std::to_string(dead_pid());
  const std::string alive = path + ".tmp." + std::to_string(::getppid());
  const std::string own = path + ".tmp." + std::to_string(::getpid());
  const std::string not_a_pid = path + ".tmp.12ab";
  const std::string other = dir + "/other.json.tmp." + std::to_string(dead_pid());
  for (const auto& f : {path, dead, alive, own, not_a_pid, other}) touch(f);
  CHECK(hk::common::remove_orphaned_temporaries(path) == 1);
  CHECK_FALSE(exists(dead));
  for (const auto& f : {path, alive, own, not_a_pid, other}) {
    CHECK(exists(f));
    ::unlink(f.c_str());
  }
  CHECK(hk::common::remove_orphaned_temporaries(dir + "/missing/x.json") == 0);
  ::rmdir(dir.c_str());
}

TEST_CASE("AtomicWriteNeverWritesThroughALinkPlantedAsItsTemporary", "[common][hostile]") {
  const std::string dir = make_temp_dir();
  const std::string path = dir + "/checkpoint.json";
  const std::string victim = dir + "/victim";
  touch(victim);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  REQUIRE(::symlink(victim.c_str(), tmp.c_str()) == 0);
  hk::common::write_file_atomically(path, "new");
  CHECK(hk::common::read_file(victim) == "partial");
  CHECK(hk::common::read_file(path) == "new");
  ::unlink(path.c_str());
  ::unlink(victim.c_str());
  ::rmdir(dir.c_str());
}
