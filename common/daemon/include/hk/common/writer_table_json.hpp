// SPDX-License-Identifier: Apache-2.0
#pragma once
// A daemon's table of remote writers by partition (writer_partitions.hpp) in its --stats-json:
// writers matched and charged to their robots (now, and the most at once), writers discovered
// but not matched (candidates), writers refused by the table's bounds, and known writers
// forgotten for being announced on another topic.

#include <nlohmann/json.hpp>

#include "hk/common/writer_partitions.hpp"

namespace hk::common {

inline nlohmann::json writer_table_json(const WriterPartitions& table) {
  return {{"writers_matched", table.size()},
          {"writers_matched_most", table.most_matched()},
          {"writer_candidates", table.candidates()},
          {"refused_writers", table.refused_writers()},
          {"writer_topic_moves", table.topic_moves()}};
}

}  // namespace hk::common
