// SPDX-License-Identifier: Apache-2.0
// Issue 16: a fleet's loop topics over real DDS (two participants on loopback, one process, no
// intra-process shortcut): one writer and one reader for a whole fleet, each robot's samples in
// its own slot, and nothing one robot's peer does reaching another robot. Also the instance
// bounds of topic_qos.hpp: a writer refuses (and counts) a robot more than it was made for, and
// a reader flooded with invented keys still admits its robots.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fleet_reader.hpp"
#include "hk/common/pinned_reader.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"

namespace {

using hk::common::DdsParticipant;
using hk::common::RobotRoster;
using Frames = hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType>;
using FleetFrames = hk::common::FleetReader<hk::SensorFrame, hk::SensorFramePubSubType>;
using OneRobotFrames = hk::common::PinnedReader<hk::SensorFrame, hk::SensorFramePubSubType>;

int test_domain() {
  if (const char* d = std::getenv("HK_TEST_DOMAIN")) return std::atoi(d);
  return 100 + static_cast<int>(::getpid() % 100);
}

struct Domain {
  Domain() {
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  }
  int domain = test_domain();
};

RobotRoster roster_of(const std::string& text) {
  RobotRoster r;
  REQUIRE(RobotRoster::parse(text, r).empty());
  return r;
}

// Three sensors: the check the controller makes on length.
bool three_sensors(const hk::SensorFrame& f, char* reason, std::size_t size) {
  if (f.x().size() == 3) return true;
  std::snprintf(reason, size, "n = %zu, expected 3", f.x().size());
  return false;
}

bool three_sensors_of_any(int, const hk::SensorFrame& f, char* reason, std::size_t size) {
  return three_sensors(f, reason, size);
}

hk::SensorFrame frame(const std::string& robot, std::uint64_t seq, std::size_t n = 3) {
  hk::SensorFrame f;
  f.robot(robot);
  f.wire_version(hk::WIRE_VERSION_CURRENT);
  f.seq(seq);
  f.motor_count(2);
  f.x(std::vector<double>(n, 0.1 * static_cast<double>(seq)));
  return f;
}

// Waits up to 10 s for `done`.
bool eventually(const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void wait_matched(const Frames& writer, int readers) {
  REQUIRE(eventually([&] { return writer.matched_readers() >= readers; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the readers' side of the match
}

// A fleet plant's sensor writer and a fleet controller's reader, on participants of their own.
struct FleetPair {
  FleetPair(const std::string& robots, std::int64_t release_after_ns)
      : fleet(roster_of(robots)),
        reader(controller, hk::topics::kSensors, fleet, hk::common::pinned_reader_qos(fleet.size()),
               three_sensors_of_any, log, "sensor frame", release_after_ns),
        writer(plant, hk::topics::kSensors, fleet.partitions(),
               hk::common::loop_writer_qos(0.01, fleet.size())) {}
  // The lines of `log`, which keeps each robot's bursts apart, as the daemons' logs do.
  static void collect(void* context, const char* line) {
    auto* self = static_cast<FleetPair*>(context);
    std::lock_guard<std::mutex> lock(self->lines_mutex);
    self->lines.emplace_back(line);
  }
  int lines_with(const std::string& text) {
    std::lock_guard<std::mutex> lock(lines_mutex);
    int n = 0;
    for (const auto& l : lines) n += l.find(text) != std::string::npos ? 1 : 0;
    return n;
  }
  Domain d;
  DdsParticipant plant{d.domain, "default", "test-fleet-plant"};
  DdsParticipant controller{d.domain, "default", "test-fleet-controller"};
  const RobotRoster fleet;
  std::mutex lines_mutex;
  std::vector<std::string> lines;
  hk::common::RateLimitedLog log{
      "test-fleet", hk::common::RateLimitedLogSettings{5, 10'000'000'000, fleet.size()},
      &FleetPair::collect, this};
  FleetFrames reader;
  Frames writer;
};

}  // namespace

TEST_CASE("OneWriterAndOneReaderCarryAFleetOfAHundredRobots", "[fleet][dds]") {
  FleetPair pair("fleet:100", 1'000'000'000);
  const RobotRoster& fleet = pair.fleet;
  FleetFrames& reader = pair.reader;
  Frames& writer = pair.writer;
  wait_matched(writer, 1);
  // Best effort: a burst of a hundred may lose a few frames, so rounds go until every robot has
  // had three (the fleet plant sends such a burst every tick; the next tick brings the next).
  int rounds = 0;
  const auto every_robot_has = [&](std::uint64_t n) {
    for (int i = 0; i < fleet.size(); ++i) {
      if (reader.counters(i).admitted < n) return false;
    }
    return true;
  };
  while (rounds < 20 && !every_robot_has(3)) {
    for (int i = 0; i < fleet.size(); ++i) {
      auto f = frame(fleet.name(i), static_cast<std::uint64_t>(rounds * 1000 + i));
      REQUIRE(writer.write(f));
    }
    ++rounds;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  INFO(rounds << " rounds");
  REQUIRE(every_robot_has(3));
  CHECK(writer.failed_writes() == 0);
  for (int i = 0; i < fleet.size(); ++i) {
    hk::SensorFrame got;
    INFO("robot " << fleet.name(i));
    REQUIRE(reader.take_newest(i, got));
    CHECK(std::string(got.robot().c_str()) == fleet.name(i));
    CHECK(got.seq() % 1000 == static_cast<std::uint64_t>(i));  // its own frames only
    CHECK_FALSE(reader.take_next(i, got));
    CHECK(reader.counters(i).pinned);
    CHECK(reader.counters(i).foreign == 0);
  }
  CHECK(reader.counters(0).other_robots == 0);
  CHECK(reader.counters(0).not_granted == 0);
}

TEST_CASE("AWriterRefusesAndCountsARobotMoreThanItWasMadeFor", "[fleet][dds]") {
  Domain d;
  DdsParticipant plant(d.domain, "default", "test-fleet-plant");
  const RobotRoster fleet = roster_of("fleet:65");
  Frames writer(plant, hk::topics::kSensors, fleet.partitions(),
                hk::common::loop_writer_qos(0.01, 64));
  for (int i = 0; i < 64; ++i) {
    auto f = frame(fleet.name(i), 1);
    REQUIRE(writer.write(f));
  }
  auto sixty_fifth = frame(fleet.name(64), 1);
  CHECK_FALSE(writer.write(sixty_fifth));
  CHECK(writer.failed_writes() == 1);
  auto again = frame(fleet.name(3), 2);  // the robots it holds still go
  CHECK(writer.write(again));
  CHECK_THROWS_AS(hk::common::loop_writer_qos(0.01, hk::common::kMaxFleetRobots + 1),
                  std::invalid_argument);
  CHECK_THROWS_AS(hk::common::pinned_reader_qos(0), std::invalid_argument);
  // The largest fleet: Fast DDS takes its reader and writer.
  const RobotRoster largest = roster_of("fleet:256");
  hk::common::RateLimitedLog log("test-fleet");
  FleetFrames reader(plant, "test/fleet", largest, hk::common::pinned_reader_qos(largest.size()),
                     three_sensors_of_any, log, "sensor frame", 1'000'000'000);
  Frames big(plant, "test/fleet", largest.partitions(),
             hk::common::loop_writer_qos(0.01, largest.size()));
  CHECK(reader.roster().size() == 256);
}

TEST_CASE("OneRobotsFaultsAndPeersChangeNothingForTheOthers", "[fleet][dds]") {
  FleetPair pair("fleet:10", 60'000'000'000);
  const RobotRoster& fleet = pair.fleet;
  FleetFrames& reader = pair.reader;
  Frames& writer = pair.writer;
  hk::common::RateLimitedLog& log = pair.log;
  DdsParticipant intruder(pair.d.domain, "default", "test-fleet-intruder");
  // A second writer in robot 5's partition only: a duplicate plant of fleet-5, or a spoofer.
  Frames robot5(intruder, hk::topics::kSensors, "fleet-5", hk::common::loop_writer_qos(0.01, 4));
  // And in a partition of no robot of the fleet: it never matches.
  Frames elsewhere(intruder, hk::topics::kSensors, "fleet-x", hk::common::loop_writer_qos(0.01, 1));
  wait_matched(writer, 1);
  wait_matched(robot5, 1);
  for (int i = 0; i < fleet.size(); ++i) {
    auto f = frame(fleet.name(i), 1);
    REQUIRE(writer.write(f));
  }
  REQUIRE(eventually([&] { return reader.counters(9).admitted == 1; }));
  // Robot 3's plant floods frames of the wrong length, then robot 4's sends one; robot 5's
  // intruder sends valid frames for fleet-5 (foreign: the plant's writer is pinned) and for
  // fleet-6 (not its partition).
  for (int k = 0; k < 20; ++k) {
    auto bad = frame("fleet-3", 2, 7);
    writer.write(bad);
  }
  auto bad4 = frame("fleet-4", 2, 7);
  writer.write(bad4);
  for (std::uint64_t k = 0; k < 50; ++k) {
    auto spoof5 = frame("fleet-5", 100 + k);
    auto spoof6 = frame("fleet-6", 100 + k);
    auto far = frame("fleet-7", 100 + k);
    robot5.write(spoof5);
    robot5.write(spoof6);
    elsewhere.write(far);
  }
  REQUIRE(eventually([&] {
    return reader.counters(5).foreign == 50 && reader.counters(0).not_granted == 50 &&
           reader.counters(3).invalid == 20 && reader.counters(4).invalid == 1;
  }));
  // Robot 3's flood is logged as its own burst of five; robot 4's one rejection still has its
  // line.
  CHECK(pair.lines_with("rejected sensor frame: fleet-3: n = 7") == 5);
  CHECK(pair.lines_with("rejected sensor frame: fleet-4: n = 7") == 1);
  for (int i = 0; i < fleet.size(); ++i) {
    auto f = frame(fleet.name(i), 3);
    REQUIRE(writer.write(f));
  }
  REQUIRE(eventually([&] { return reader.counters(9).admitted == 2; }));
  for (int i = 0; i < fleet.size(); ++i) {
    INFO("robot " << fleet.name(i));
    const auto c = reader.counters(i);
    CHECK(c.admitted == 2);  // frames 1 and 3 of its own plant, nothing else
    CHECK(c.invalid == (i == 3 ? 20u : i == 4 ? 1u : 0u));
    CHECK(c.foreign == (i == 5 ? 50u : 0u));
    CHECK(c.overwritten == 0);
    hk::SensorFrame got;
    REQUIRE(reader.take_next(i, got));
    CHECK(got.seq() == 1);
    REQUIRE(reader.take_next(i, got));
    CHECK(got.seq() == 3);
    CHECK_FALSE(reader.take_next(i, got));
  }
  CHECK(reader.counters(0).other_robots == 0);  // fleet-x's writer never matched
  CHECK(log.total("sensor frame from a writer of another robot") == 50);
}

TEST_CASE("ASingleRobotReaderOfAFleetPlantCountsTheOtherRobotsAsSiblingsOnly", "[fleet][dds]") {
  Domain d;
  DdsParticipant plant(d.domain, "default", "test-fleet-plant");
  DdsParticipant controller(d.domain, "default", "test-fleet-controller");
  const RobotRoster fleet = roster_of("fleet:100");
  hk::common::RateLimitedLog log("test-fleet");
  OneRobotFrames reader(controller, hk::topics::kSensors, "fleet-70",
                        hk::common::pinned_reader_qos(), three_sensors, log, "sensor frame",
                        60'000'000'000);
  Frames writer(plant, hk::topics::kSensors, fleet.partitions(),
                hk::common::loop_writer_qos(0.01, fleet.size()));
  wait_matched(writer, 1);
  // The first round: fleet-00 ... fleet-69 come before the reader follows the fleet's writer
  // (other robots, logged), fleet-71 ... fleet-99 after it (siblings, counted). Each took one of
  // the reader's instances for good, and fleet-70 still found one (with 64 it did not).
  // Paced a little (a best-effort burst of a hundred can lose a few to a busy listener).
  const auto round = [&](std::uint64_t seq) {
    for (int i = 0; i < fleet.size(); ++i) {
      auto f = frame(fleet.name(i), seq);
      REQUIRE(writer.write(f));
      if (i % 10 == 9) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  };
  round(1);
  REQUIRE(eventually([&] { return reader.counters().admitted == 1; }));
  round(2);
  REQUIRE(eventually([&] { return reader.counters().admitted == 2; }));
  const bool all = eventually([&] { return reader.counters().siblings == 29 + 99; });
  INFO("siblings " << reader.counters().siblings << ", other robots "
                   << reader.counters().other_robots);
  REQUIRE(all);
  CHECK(reader.counters().other_robots == 70);
  CHECK(log.total("sensor frame of another robot") == 70);
  CHECK_FALSE(reader.counters().instances_spent);
}

// Fast DDS 2.9.1 never frees a reader's instance (topic_qos.hpp): a robot heard from keeps its
// own whatever keys follow, and a reader whose instances are all taken before one of its robots
// was heard from says so.
TEST_CASE("InventedKeysBeyondTheReadersInstancesNeverDisplaceARobotHeardFrom", "[fleet][dds]") {
  Domain d;
  DdsParticipant plant(d.domain, "default", "test-fleet-plant");
  DdsParticipant flooder(d.domain, "default", "test-fleet-flooder");
  DdsParticipant controller(d.domain, "default", "test-fleet-controller");
  hk::common::RateLimitedLog log("test-fleet");
  OneRobotFrames heard(controller, hk::topics::kSensors, "victim", hk::common::pinned_reader_qos(),
                       three_sensors, log, "sensor frame", 60'000'000'000);
  // Three writers of 256 invented keys each, in the victim's partition: 768 instances offered to
  // readers that hold 319.
  std::vector<std::unique_ptr<Frames>> floods;
  for (int w = 0; w < 3; ++w) {
    floods.push_back(
        std::make_unique<Frames>(flooder, hk::topics::kSensors, "victim",
                                 hk::common::loop_writer_qos(0.01, hk::common::kMaxFleetRobots)));
  }
  Frames writer(plant, hk::topics::kSensors, "victim", hk::common::loop_writer_qos(0.01));
  for (auto& f : floods) wait_matched(*f, 1);
  wait_matched(writer, 1);
  auto first = frame("victim", 0);
  REQUIRE(writer.write(first));
  REQUIRE(eventually([&] { return heard.counters().admitted == 1; }));
  // A reader created now hears the flood before the victim.
  OneRobotFrames unheard(controller, hk::topics::kSensors, "victim",
                         hk::common::pinned_reader_qos(), three_sensors, log, "sensor frame",
                         60'000'000'000);
  for (auto& f : floods) wait_matched(*f, 2);
  wait_matched(writer, 2);
  for (int w = 0; w < 3; ++w) {
    for (int k = 0; k < hk::common::kMaxFleetRobots; ++k) {
      auto f = frame("invented-" + std::to_string(w) + "-" + std::to_string(k), 1);
      REQUIRE(floods[static_cast<std::size_t>(w)]->write(f));
    }
  }
  const int instances = hk::common::kMaxFleetRobots + hk::common::kPinnedReaderSpareInstances;
  REQUIRE(eventually([&] { return heard.counters().other_robots >= instances - 1u; }));
  // Best effort, behind a flood still being refused: paced, and new frames until five more
  // arrive (a displaced instance would admit none).
  std::uint64_t seq = 1;
  REQUIRE(eventually([&] {
    auto f = frame("victim", seq++);
    REQUIRE(writer.write(f));
    return heard.counters().admitted >= 6;
  }));
  CHECK_FALSE(heard.counters().instances_spent);
  CHECK(heard.counters().other_robots == instances - 1u);  // the rest never reached it
  // The reader that heard the flood first: invented keys took all its instances.
  CHECK(unheard.counters().other_robots == static_cast<std::uint64_t>(instances));
  CHECK(unheard.counters().instances_spent);
  CHECK(unheard.counters().admitted == 0);
}

// The table of writers by partition (writer_partitions.hpp) is bounded; a daemon records only
// writers of its own robots on the topics it admits by partition, so writers elsewhere on the
// domain cannot fill it and lock out a plant that comes later. A participant watching every
// partition records them all.
TEST_CASE("WritersOfOtherRobotsTakeNoRoomInADaemonsTableOfWriters", "[fleet][dds]") {
  Domain d;
  DdsParticipant fleet(d.domain, "default", "test-watching-fleet", "", "",
                       {{"fleet-0", "fleet-1"}, {hk::topics::kSensors}});
  DdsParticipant everything(d.domain, "default", "test-watching-all");
  DdsParticipant peer(d.domain, "default", "test-writers-elsewhere");
  std::vector<std::unique_ptr<Frames>> elsewhere;
  for (int i = 0; i < 20; ++i) {
    elsewhere.push_back(std::make_unique<Frames>(peer, hk::topics::kSensors,
                                                 "other-" + std::to_string(i),
                                                 hk::common::loop_writer_qos(0.01, 1)));
  }
  // And on a topic the fleet does not admit by partition, in its robot's partition.
  hk::common::TopicWriter<hk::PlantPose, hk::PlantPosePubSubType> poses(
      peer, hk::topics::kPose, "fleet-1", hk::common::state_writer_qos(1));
  Frames ours(peer, hk::topics::kSensors, "fleet-1", hk::common::loop_writer_qos(0.01, 1));
  // No reader here matches them: they are candidates (writer_partitions.hpp), charged to no one.
  REQUIRE(eventually([&] { return everything.writer_partitions().candidates() == 22; }));
  REQUIRE(eventually([&] { return fleet.writer_partitions().candidates() == 1; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  CHECK(fleet.writer_partitions().candidates() == 1);
  CHECK(fleet.writer_partitions().size() == 0);
  CHECK(fleet.writer_partitions().refused_writers() == 0);
}

// A writer is charged to its robots only once one of the daemon's readers matches it (with the
// secure profile: once access control has let it pair). Writers that never match, here for an
// incompatible ownership (as access control refuses a pairing, after discovery), take no room:
// four participants of as many as a participant may have matched fill the table of candidates,
// and a good writer that comes after them is still charged and admitted (before, these 4096
// writers filled the table and the good one was refused).
TEST_CASE("WritersThatMatchNoReaderTakeNoRoomAndAdmitNothing", "[fleet][dds][hostile]") {
  Domain d;
  DdsParticipant controller(d.domain, "default", "test-charged-controller", "", "",
                            {{"fleet-0", "fleet-1"}, {hk::topics::kSensors}});
  const RobotRoster fleet = roster_of("fleet-0,fleet-1");
  hk::common::RateLimitedLog log("test-fleet");
  FleetFrames reader(controller, hk::topics::kSensors, fleet,
                     hk::common::pinned_reader_qos(fleet.size()), three_sensors_of_any, log,
                     "sensor frame", 1'000'000'000);
  // Exclusive ownership, where the reader asks for shared: never matched.
  auto exclusive = hk::common::loop_writer_qos(0.01, 1);
  exclusive.ownership().kind = eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
  const int per_participant = hk::common::WriterPartitions::kMaxPerParticipant;
  std::vector<std::unique_ptr<DdsParticipant>> peers;
  std::vector<std::unique_ptr<Frames>> refused;
  for (int p = 0; p < 4; ++p) {
    peers.push_back(std::make_unique<DdsParticipant>(d.domain, "default",
                                                     "test-unmatched-" + std::to_string(p)));
    for (int i = 0; i < per_participant; ++i) {
      refused.push_back(
          std::make_unique<Frames>(*peers.back(), hk::topics::kSensors, "fleet-1", exclusive));
    }
  }
  const std::size_t all = 4 * static_cast<std::size_t>(per_participant);
  REQUIRE(eventually([&] { return controller.writer_partitions().candidates() == all; }));
  CHECK(controller.writer_partitions().size() == 0);
  CHECK(controller.writer_partitions().refused_writers() == 0);
  DdsParticipant plant(d.domain, "default", "test-good-plant");
  Frames good(plant, hk::topics::kSensors, "fleet-1", hk::common::loop_writer_qos(0.01, 1));
  wait_matched(good, 1);
  REQUIRE(eventually([&] { return controller.writer_partitions().size() == 1; }));
  // The good writer's discovery forgot the oldest candidate to make room.
  CHECK(controller.writer_partitions().refused_writers() == 1);
  std::uint64_t seq = 1;
  REQUIRE(eventually([&] {
    auto f = frame("fleet-1", seq++);
    REQUIRE(good.write(f));
    return reader.counters(1).admitted >= 3;
  }));
  for (const auto& w : refused) CHECK(w->matched_readers() == 0);
  CHECK(reader.counters(1).not_granted == 0);
  // Writers that leave leave no candidate behind.
  refused.clear();
  REQUIRE(eventually([&] { return controller.writer_partitions().candidates() == 0; }));
}
