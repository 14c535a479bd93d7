// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hk/monitor/experiment_signatures.hpp"
#include "hk/monitor/record_table.hpp"

using namespace hk::monitor;

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

TEST_CASE("RecordTableReadsColumnsAndNamesBadLines", "[monitor][signatures]") {
  const std::string path = "record_table_test.csv";
  {
    std::ofstream f(path);
    f << "t,f,power\n0,0.5,1\n0,1,2\n\n0.5,0.5,3\n";
  }
  const RecordTable t = RecordTable::load(path);
  CHECK(t.rows() == 3);
  CHECK(t.column("power") == std::vector<double>{1, 2, 3});
  CHECK_THROWS_WITH(t.column("nope"), Catch::Contains("no column 'nope'"));
  {
    std::ofstream f(path);
    f << "a,b\n1,2\n3\n";
  }
  CHECK_THROWS_WITH(RecordTable::load(path), Catch::Contains(":3:"));
  {
    std::ofstream f(path);
    f << "a,b\n1,x\n";
  }
  CHECK_THROWS_WITH(RecordTable::load(path), Catch::Contains(":2:"));
  std::remove(path.c_str());
  CHECK_THROWS(RecordTable::load(path));
}

TEST_CASE("UnknownExperimentIsRefused", "[monitor][signatures]") {
  CHECK_THROWS_WITH(experiment_signatures("no-such", ".", {}), Catch::Contains("no-such"));
}
