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
