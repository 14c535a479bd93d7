#include <catch2/catch.hpp>

#include <dirent.h>
#include <sys/stat.h>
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
