// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "hk/common/topic_names.hpp"
#include "hk/monitor/sample_admission.hpp"

namespace {

// The writers' topic: the quotas are per topic (writer_partitions.hpp).
const std::uint8_t kTopic = hk::topics::topic_slot(hk::topics::kPose);

using hk::common::WriterGuid;
using hk::monitor::Admission;
using hk::monitor::SampleAdmission;

WriterGuid guid(unsigned char k) {
  WriterGuid g{};
  g[0] = k;
  return g;
}

SampleAdmission::Limits limits() {
  SampleAdmission::Limits l;
  l.max_sensors = 64;
  l.max_motors = 32;
  l.wire_version = 2;
  return l;
}

}  // namespace

TEST_CASE("ASampleIsLookedAtOnlyFromAWriterOfItsRobotsPartition", "[sample_admission]") {
  hk::common::WriterPartitions partitions(16);
  REQUIRE(partitions.discovered(guid(1), {"rob"}, kTopic));
  REQUIRE(partitions.discovered(guid(2), {"other"}, kTopic));
  partitions.matched(guid(1));
  partitions.matched(guid(2));
  SampleAdmission admission("", 4, limits());
  CHECK(admission.sample("rob", guid(1), partitions) == Admission::kAdmitted);
  CHECK(admission.sample("rob", guid(2), partitions) == Admission::kOutsidePartition);
  CHECK(admission.sample("rob", guid(9), partitions) == Admission::kOutsidePartition);  // unknown
  CHECK(admission.counters().outside_partition == 2);
}

TEST_CASE("ARobotNameThatIsNotAnIdentifierGoesNoFurther", "[sample_admission]") {
  hk::common::WriterPartitions partitions(16);
  CHECK_FALSE(partitions.discovered(guid(1), {"*"}, kTopic));  // names no robot: not recorded
  SampleAdmission admission("", 4, limits());
  for (const char* name : {"../x", "a b", "$(touch X)", "", "r\n"}) {
    CHECK(admission.sample(name, guid(1), partitions) == Admission::kBadName);
  }
  CHECK(admission.counters().bad_names == 5);
  CHECK(admission.counters().outside_partition == 0);
}

TEST_CASE("WithRobotOnlyThatRobotIsLookedAtAndOthersAreNotCounted", "[sample_admission]") {
  hk::common::WriterPartitions partitions(16);
  REQUIRE(partitions.discovered(guid(1), {"a", "b"}, kTopic));
  partitions.matched(guid(1));
  SampleAdmission admission("a", 4, limits());
  CHECK(admission.sample("a", guid(1), partitions) == Admission::kAdmitted);
  CHECK(admission.sample("b", guid(1), partitions) == Admission::kNotWanted);
  CHECK(admission.counters().outside_partition == 0);
  CHECK(admission.counters().bad_names == 0);
}

TEST_CASE("NewRobotsAreBoundedInShapeAndNumber", "[sample_admission]") {
  SampleAdmission admission("", 2, limits());
  CHECK(admission.new_robot(3, 3, 0) == Admission::kAdmitted);
  CHECK(admission.new_robot(0, 3, 0) == Admission::kBadShape);
  CHECK(admission.new_robot(65, 3, 0) == Admission::kBadShape);
  CHECK(admission.new_robot(3, 33, 0) == Admission::kBadShape);
  CHECK(admission.new_robot(3, 3, 2) == Admission::kTooManyRobots);
  admission.refuse();
  CHECK(admission.counters().refused_robots == 2);
}

TEST_CASE("AFrameMustBeOfThisWireVersionAndSizeFiniteAndFromThePinnedWriter",
          "[sample_admission]") {
  SampleAdmission admission("", 4, limits());
  hk::common::WriterPin pin(1'000'000'000);
  const std::vector<double> good{0.1, 0.2, 0.3};
  std::vector<double> bad = good;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK(admission.frame(pin, 1, good.data(), 3, 3, guid(1), 0) == Admission::kOtherWireVersion);
  CHECK(admission.frame(pin, 2, good.data(), 2, 3, guid(1), 0) == Admission::kInvalid);
  CHECK(admission.frame(pin, 2, bad.data(), 3, 3, guid(1), 0) == Admission::kInvalid);
  CHECK_FALSE(pin.pinned());  // refused frames pin nobody
  CHECK(admission.frame(pin, 2, good.data(), 3, 3, guid(1), 10) == Admission::kAdmitted);
  CHECK(admission.frame(pin, 2, good.data(), 3, 3, guid(2), 20) == Admission::kForeignWriter);
  CHECK(admission.frame(pin, 2, good.data(), 3, 3, guid(1), 30) == Admission::kAdmitted);
  CHECK(admission.counters().other_wire_version == 1);
}

TEST_CASE("ARobotsEntryIsMadeOnlyFromAFrameOfThisWireVersionWithFiniteValues",
          "[sample_admission]") {
  SampleAdmission admission("", 4, limits());
  const std::vector<double> good{0.1, 0.2};
  const std::vector<double> bad{0.1, std::numeric_limits<double>::infinity()};
  CHECK(admission.first_frame(1, good.data(), 2) == Admission::kOtherWireVersion);
  CHECK(admission.first_frame(2, bad.data(), 2) == Admission::kInvalid);
  CHECK(admission.first_frame(2, good.data(), 2) == Admission::kAdmitted);
  CHECK(admission.counters().other_wire_version == 1);
  CHECK(admission.counters().bad_first_frames == 1);
  CHECK(admission.new_robot(2, 200, 0) == Admission::kBadShape);
  CHECK(admission.counters().bad_shape == 1);
}
