// SPDX-License-Identifier: Apache-2.0
#pragma once
// One DDS participant per daemon, created from a named Fast DDS XML profile, with the topics,
// writers and readers of the wire contract. RAII: entities are created in the order of Fast DDS's
// examples (participant -> type -> topic -> publisher/subscriber -> writer/reader) and destroyed
// with delete_contained_entities(). Every QoS is set explicitly (topic_qos.hpp); data-sharing is
// off.
//
// Profiles: `profile` is either a name, read from PROFILES_DIR/NAME.xml (PROFILES_DIR is
// $HK_PROFILES_DIR, else the build's deploy/profiles), or a path to an XML file whose participant
// profile has the file's base name. Shipped profiles: "default" (shared memory + UDPv4 on
// 127.0.0.1), "udp" (UDPv4 on 127.0.0.1), "discovery-server", "secure" (DDS Security) and "lan"
// (opt-in: multicast on every interface). Nothing here is real-time safe except
// TopicWriter::write() and TopicReader::take().
//
// Partitions: every writer and reader belongs to one robot's partition (the robot's name,
// topic_names.hpp) or, for a reader of every robot, to kEveryRobot; the participant keeps one
// publisher and one subscriber per partition. It also learns from discovery which partitions each
// remote writer publishes in, charged once one of its readers matches the writer
// (writer_partitions.hpp), so a reader of every robot can refuse a sample whose key names a robot
// its writer may not speak for.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hk/common/dds_duration.hpp"
#include "hk/common/writer_partitions.hpp"

namespace hk::common {

namespace fdds = eprosima::fastdds::dds;

// The --help text of every daemon's --profile option: the profiles deploy/profiles/ ships.
inline constexpr const char* kProfileOptionHelp =
    "DDS participant profile: default (shared memory + UDP on 127.0.0.1), udp (UDP on 127.0.0.1), "
    "discovery-server (a Fast DDS discovery server on 127.0.0.1:11811), secure (authentication, "
    "access control and encryption; see deploy/security/), lan (UDP multicast on every interface: "
    "opt-in, for real networks), or a path to an XML profile file";

// The XML file a profile name or path stands for. Throws std::runtime_error when it is missing.
std::string profile_file(const std::string& profile);

// Which remote writers a participant records by partition (writer_partitions.hpp): those of the
// daemon's robots (`partitions`) on the topics whose samples it admits by partition (`topics`).
// Empty: every partition, every hk/ topic (a reader of every robot).
struct WriterWatch {
  std::vector<std::string> partitions;
  std::vector<std::string> topics;
};

class DdsParticipant {
 public:
  // `identity` is who the participant is for DDS Security (plant, controller, monitor, operator;
  // for `robot`'s own identity, if there is one, plant-ROBOT or controller-ROBOT; $HK_IDENTITY
  // overrides it): a profile that enables security gets its certificate, key and signed
  // documents from security_dir() (security_files.hpp). Other profiles ignore it.
  // `watch`: the writers writer_partitions() records; others take no room in that table, so
  // writers elsewhere on the domain, or on topics the daemon does not read, cannot fill it (with
  // the secure profile only identities granted one of these robots and topics can).
  // Throws std::runtime_error naming the profile, the file and the domain when Fast DDS refuses.
  DdsParticipant(int domain_id, const std::string& profile, const std::string& name,
                 const std::string& identity = "", const std::string& robot = "",
                 const WriterWatch& watch = {});
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  // The publisher and the subscriber of `partition` (created on first use): one partition, or
  // several separated by commas.
  fdds::Publisher* publisher(const std::string& partition);
  fdds::Subscriber* subscriber(const std::string& partition);
  // The partitions of the remote writers discovered so far, charged once matched.
  const WriterPartitions& writer_partitions() const { return discovery_.writers; }
  // A reader's match status changed: for readers with a listener of their own (FleetReader), of
  // which Fast DDS then tells the participant's listener nothing. Other readers' matches reach
  // writer_partitions() by themselves.
  void reader_matched(fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& status) {
    discovery_.on_subscription_matched(reader, status);
  }
  const std::string& profile_path() const { return profile_path_; }
  // How long after a writer has matched its readers before they surely receive its samples:
  // matching is not symmetric in time (the readers may learn of the writer a little later than it
  // learnt of them), and with DDS Security a reader decrypts only once the writer's crypto tokens
  // have reached it, which comes after the match (measured: up to a few hundred ms under load).
  std::chrono::nanoseconds reader_settle_time() const {
    return secure_ ? std::chrono::seconds(2) : std::chrono::milliseconds(500);
  }
  // How long a daemon stays after its loop ends, before the participant goes: a best-effort
  // reader drops the samples it has not taken yet when the writer's participant leaves (across
  // hosts a monitor lost the last frames of a lockstep run), and a lockstep plant that lost the
  // last answer sends its frame again meanwhile. The one exit linger of every daemon.
  static constexpr std::chrono::milliseconds exit_linger() {
    return std::chrono::milliseconds(500);
  }
  // The error of a writer or reader Fast DDS did not create: "cannot create a writer on hk/sensors
  // in partition 'b'", with the secure profile followed by the identity whose permissions may
  // have refused it.
  std::runtime_error refused(const char* what, const std::string& topic,
                             const std::string& partition) const;

  // The topic `name` of type PubSubType (registered on first use).
  template <typename PubSubType>
  fdds::Topic* topic(const std::string& name) {
    auto found = topics_.find(name);
    if (found != topics_.end()) return found->second;
    fdds::TypeSupport type(new PubSubType());
    if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type.get_type_name());
    }
    fdds::Topic* topic =
        participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("cannot create topic " + name);
    topics_[name] = topic;
    return topic;
  }

 private:
  // At most this many remote writers are known by partition (about 10 per robot).
  static constexpr std::size_t kMaxKnownWriters = 4096;
  struct Discovery : fdds::DomainParticipantListener {
    void on_publisher_discovery(fdds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
    void on_subscription_matched(fdds::DataReader* reader,
                                 const fdds::SubscriptionMatchedStatus& status) override;
    bool watched_topic(const std::string& topic) const;
    WriterPartitions writers{kMaxKnownWriters};
    std::set<std::string, std::less<>> partitions;  // empty: every partition
    std::set<std::string, std::less<>> topics;      // empty: every hk/ topic
  };
  Discovery discovery_;
  fdds::DomainParticipant* participant_ = nullptr;
  std::map<std::string, fdds::Publisher*> publishers_;
  std::map<std::string, fdds::Subscriber*> subscribers_;
  std::map<std::string, fdds::Topic*> topics_;
  std::string profile_path_;
  std::string identity_;
  bool secure_ = false;
};

// A writer of samples of type T on one topic, in one robot's partition or several (a fleet's:
// "a,b,c").
template <typename T, typename PubSubType>
class TopicWriter {
 public:
  TopicWriter(DdsParticipant& participant, const std::string& topic, const std::string& partition,
              const fdds::DataWriterQos& qos)
      : publisher_(participant.publisher(partition)) {
    writer_ = publisher_->create_datawriter(participant.topic<PubSubType>(topic), qos);
    if (writer_ == nullptr) throw participant.refused("writer", topic, partition);
  }
  ~TopicWriter() { publisher_->delete_datawriter(writer_); }
  TopicWriter(const TopicWriter&) = delete;
  TopicWriter& operator=(const TopicWriter&) = delete;

  // False when Fast DDS refused the sample (a resource limit: an instance more than the writer was
  // made for, topic_qos.hpp); counted in failed_writes().
  bool write(T& sample) {
    if (writer_->write(&sample)) return true;
    failed_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::uint64_t failed_writes() const { return failed_.load(std::memory_order_relaxed); }
  // Reliable writers: blocks until every matched reader has acknowledged what was written, or
  // `timeout` passes (false). For an exit that must not lose its last samples.
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
    return writer_->wait_for_acknowledgments(dds_duration_ns(timeout.count())) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  // Readers currently matched.
  int matched_readers() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  fdds::Publisher* publisher_;
  fdds::DataWriter* writer_;
  std::atomic<std::uint64_t> failed_{0};
};

// A reader of samples of type T on one topic, in one robot's partition or kEveryRobot's, with a
// wait for data that never busy-polls.
template <typename T, typename PubSubType>
class TopicReader {
 public:
  TopicReader(DdsParticipant& participant, const std::string& topic, const std::string& partition,
              const fdds::DataReaderQos& qos)
      : subscriber_(participant.subscriber(partition)) {
    reader_ = subscriber_->create_datareader(participant.topic<PubSubType>(topic), qos);
    if (reader_ == nullptr) throw participant.refused("reader", topic, partition);
    reader_->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
    wait_set_.attach_condition(reader_->get_statuscondition());
  }
  ~TopicReader() {
    wait_set_.detach_condition(reader_->get_statuscondition());
    subscriber_->delete_datareader(reader_);
  }
  TopicReader(const TopicReader&) = delete;
  TopicReader& operator=(const TopicReader&) = delete;

  // Takes the next valid sample, if any.
  bool take(T& sample) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }

  // Takes the next valid sample, if any, with the GUID of the writer that sent it.
  bool take(T& sample, std::array<std::uint8_t, 16>& writer) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      for (std::size_t i = 0; i < writer.size(); ++i) writer[i] = info.publication_handle.value[i];
      return true;
    }
    return false;
  }

  // Triggered while data is available: for a WaitSet of another thread (DaemonTelemetry).
  fdds::Condition& data_condition() { return reader_->get_statuscondition(); }

  // Blocks until data may be available or `timeout` passes. Returns false on timeout.
  bool wait(std::chrono::nanoseconds timeout) {
    fdds::ConditionSeq active;
    return wait_set_.wait(active, dds_duration_ns(timeout.count())) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  fdds::Subscriber* subscriber_;
  fdds::DataReader* reader_;
  fdds::WaitSet wait_set_;
};

}  // namespace hk::common
