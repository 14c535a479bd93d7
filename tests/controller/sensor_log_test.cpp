// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <sstream>

#include "hk/controller/sensor_log.hpp"

using hk::controller::SensorLogError;
using hk::controller::SensorLogReader;

namespace {

// Reads every row; returns the error message, or "" when the whole input was read.
std::string read_all(const std::string& text, int* rows = nullptr, int max_columns = 128) {
  std::istringstream in(text);
  SensorLogReader reader(in, max_columns);
  Eigen::VectorXd row;
  int count = 0;
  try {
    while (reader.next(row)) ++count;
  } catch (const SensorLogError& e) {
    if (rows) *rows = count;
    return e.what();
  }
  if (rows) *rows = count;
  return "";
}

}  // namespace

TEST_CASE("SensorLogSkipsCommentsAndBlankLines", "[sensor_log]") {
  std::istringstream in("# x0,x1\n\n 0.5 , -1e-3\r\n  # mid comment\n2,3\n");
  SensorLogReader reader(in, 128);
  Eigen::VectorXd row;
  REQUIRE(reader.next(row));
  CHECK(reader.columns() == 2);
  CHECK(reader.line() == 3);
  CHECK(row(0) == 0.5);
  CHECK(row(1) == -1e-3);
  REQUIRE(reader.next(row));
  CHECK(reader.line() == 5);
  CHECK(row(1) == 3.0);
  CHECK_FALSE(reader.next(row));
}

TEST_CASE("SensorLogErrorsNameTheLine", "[sensor_log]") {
  int rows = 0;
  CHECK(read_all("1,2\n3,4,5\n", &rows) == "line 2: expected 2 values (as on line 1), found 3");
  CHECK(rows == 1);
  CHECK(read_all("1,2\n#c\n3\n") == "line 3: expected 2 values (as on line 1), found 1");
  CHECK(read_all("1,abc\n") == "line 1: value 2 'abc' is not a number");
  CHECK(read_all("1,2x\n") == "line 1: value 2 '2x' is not a number");
  CHECK(read_all("1,,2\n") == "line 1: value 2 is empty");
  CHECK(read_all("nan,1\n") == "line 1: value 1 'nan' is not a finite number");
  CHECK(read_all("1,2\n1,-inf\n") == "line 2: value 2 '-inf' is not a finite number");
  CHECK(read_all("1,1e999\n") == "line 1: value 2 '1e999' is not a finite number");
  CHECK(read_all("1,2,3\n", nullptr, 2) == "line 1: 3 values, more than the 2 sensors supported");
  CHECK(read_all("", &rows) == "");
  CHECK(rows == 0);
}

// Issue 12: a 1 GB line aborted hk-replay with bad_alloc, 10 MB fields were echoed, and 0x10 and
// 1e-400 were taken silently.
TEST_CASE("SensorLogRefusesHostileInputWithoutReadingIt", "[sensor_log][hostile]") {
  const std::size_t max = SensorLogReader::kMaxLineBytes;
  CHECK(read_all("1" + std::string(max - 1, ' ') + "\n") == "");  // long but legal
  int rows = 0;
  CHECK(read_all("1\n" + std::string(max + 1, '1') + "\n", &rows) ==
        "line 2: longer than 65536 bytes");
  CHECK(rows == 1);
  const std::string huge(10'000'000, 'z');
  const std::string message = read_all("1," + huge.substr(0, 60000) + "\n");
  CHECK(message.size() < 120);
  CHECK_THAT(message, Catch::StartsWith("line 1: value 2 'zzzzzzzz") &&
                          Catch::Contains("(60000 bytes)' is not a number"));
  CHECK(read_all("1,\x1b[2J\n") == "line 1: value 2 '\\x1b[2J' is not a number");
  for (const char* bad : {"0x10", "1e-400", "1e", ".", "+", "1.2.3", "1e+", "0x1p3", " 1 2"}) {
    INFO(bad);
    CHECK_FALSE(read_all(std::string("1,") + bad + "\n").empty());
  }
  CHECK(read_all("1,1e-400\n") == "line 1: value 2 '1e-400' is too small for a double (underflow)");
  for (const char* ok :
       {"1", "-1", "+1.5", ".5", "5.", "1e5", "1E-5", "-0", "2.2250738585072014e-308"}) {
    INFO(ok);
    CHECK(read_all(std::string("1,") + ok + "\n") == "");
  }
  CHECK(read_all("1,2") == "");                          // no newline at the end
  CHECK(read_all("1,4.9406564584124654e-324\n") == "");  // a subnormal, as %.17g writes it
}
