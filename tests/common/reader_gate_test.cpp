// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "hk/common/reader_gate.hpp"

using hk::common::ReaderGate;

TEST_CASE("WithoutWaitReadersTheGateIsOpen", "[reader_gate]") {
  ReaderGate gate(0, 500);
  CHECK(gate.open(0, 0));
}

TEST_CASE("TheGateOpensOnceTheReadersHaveSettled", "[reader_gate]") {
  ReaderGate gate(2, 500);
  CHECK_FALSE(gate.open(1, 0));
  CHECK_FALSE(gate.open(2, 100));  // matched now, not settled
  CHECK_FALSE(gate.open(2, 599));
  CHECK(gate.open(2, 600));
  CHECK(gate.open(0, 700));  // and stays open
}

TEST_CASE("AReaderLeavingBeforeTheSettleTimeRestartsIt", "[reader_gate]") {
  ReaderGate gate(2, 500);
  CHECK_FALSE(gate.open(2, 0));
  CHECK_FALSE(gate.open(1, 300));
  CHECK_FALSE(gate.open(2, 400));
  CHECK_FALSE(gate.open(2, 800));
  CHECK(gate.open(2, 900));
}
