#pragma once
// Which robots each remote writer may speak for, and on which topic, learnt from discovery. Each
// robot's samples live in the DDS partition named for it (robot_partition.hpp), and with the secure
// profile the permissions grant partitions per identity, so a writer's partitions are what it is
// allowed to publish. A reader of every robot (the monitor's "*") gets samples from writers of many
// partitions; a sample of robot R is admissible only from a writer whose partitions match R
// (fnmatch patterns, as DDS matches partitions), so the plant of robot A cannot speak for B even
// though the sample's key says B. Writers in the default partition ("") match no robot.
// writers_for() counts the remote writers of a topic for a robot: a daemon that sees another
// writer of its own role and robot (a second controller on hk/motors, a second plant on
// hk/sensors) reports the duplicate before either is followed.
// At most `capacity` writers are known; the ones discovered beyond that are refused (counted)
// until others leave. No DDS here: a writer is its 16-byte GUID. Thread-safe: discovery runs on
// Fast DDS's thread, admits() on the daemon's. admits() does not allocate.

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "hk/common/writer_pin.hpp"

namespace hk::common {

class WriterPartitions {
 public:
  explicit WriterPartitions(std::size_t capacity) : capacity_(capacity) {}

  // A writer discovered (or its QoS changed) with these partitions. False when the table is full
  // and the writer is new: it is not recorded, and its samples will not be admitted.
  bool discovered(const WriterGuid& writer, const std::string& topic,
                  const std::vector<std::string>& partitions);
  void removed(const WriterGuid& writer);

  // True when `writer` is known and one of its partitions matches `robot`.
  bool admits(const WriterGuid& writer, std::string_view robot) const;

  // How many known writers of `topic` have a partition that matches `robot`.
  int writers_for(std::string_view topic, std::string_view robot) const;

  std::size_t size() const;
  std::uint64_t refused_writers() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  struct Writer {
    std::string topic;
    std::vector<std::string> partitions;
  };
  static bool matches(const Writer& w, const char* robot);
  std::map<WriterGuid, Writer> writers_;
  std::uint64_t refused_ = 0;
};

}  // namespace hk::common
