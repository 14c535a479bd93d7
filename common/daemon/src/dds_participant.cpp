// SPDX-License-Identifier: Apache-2.0
#include "hk/common/dds_participant.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "hk/common/daemon_log.hpp"
#include "hk/common/fastdds_log.hpp"
#include "hk/common/security_files.hpp"
#include "hk/common/topic_names.hpp"

namespace hk::common {
namespace {

bool is_file(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

std::string profiles_dir() {
  if (const char* dir = std::getenv("HK_PROFILES_DIR"); dir != nullptr && *dir != '\0') return dir;
  return HK_DEFAULT_PROFILES_DIR;
}

std::string profile_name_of(const std::string& profile) {
  const auto slash = profile.find_last_of('/');
  std::string name = slash == std::string::npos ? profile : profile.substr(slash + 1);
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".xml") == 0)
    name.resize(name.size() - 4);
  return name;
}

}  // namespace

std::string profile_file(const std::string& profile) {
  const bool is_path = profile.find('/') != std::string::npos ||
                       (profile.size() > 4 && profile.compare(profile.size() - 4, 4, ".xml") == 0);
  const std::string path = is_path ? profile : profiles_dir() + "/" + profile + ".xml";
  if (!is_file(path)) {
    throw std::runtime_error("DDS profile '" + profile + "': no file " + path +
                             (is_path ? "" : " (set HK_PROFILES_DIR or give a path)"));
  }
  return path;
}

DdsParticipant::DdsParticipant(int domain_id, const std::string& profile, const std::string& name,
                               const std::string& identity, const std::string& robot,
                               const WriterWatch& watch)
    : profile_path_(profile_file(profile)) {
  discovery_.partitions.insert(watch.partitions.begin(), watch.partitions.end());
  discovery_.topics.insert(watch.topics.begin(), watch.topics.end());
  route_fastdds_log(name);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile_path_) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profile file " + profile_path_ + " could not be loaded");
  }
  const std::string profile_name = profile_name_of(profile);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_name, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profile file " + profile_path_ + " has no participant profile '" +
                             profile_name + "'");
  }
  qos.name(name);
  std::map<std::string, std::string> properties;
  for (const auto& p : qos.properties().properties()) properties[p.name()] = p.value();
  secure_ = enables_security(properties);
  const std::string who = security_identity(identity, robot);
  identity_ = who;
  for (const auto& p : security_file_properties(properties, security_dir(), who)) {
    qos.properties().properties().emplace_back(p.name, p.value);
  }
  // The listener hears of writers (data_writer discovery is not a status; own ones are skipped)
  // and of the matches of readers that have no listener of their own.
  participant_ = factory->create_participant(domain_id, qos, &discovery_,
                                             fdds::StatusMask::subscription_matched());
  if (participant_ == nullptr) {
    throw std::runtime_error(
        "cannot create a DDS participant in domain " + std::to_string(domain_id) +
        " with profile " + profile_path_ +
        (secure_ ? " as security identity '" + who + "' from " + security_dir() +
                       " (check the files with: openssl smime -verify -in DIR/permissions.p7s "
                       "-CAfile DIR/ca.pem)"
                 : ""));
  }
  if (secure_) {
    log_printf(LogLevel::kInfo, "%s: DDS Security identity '%s' from %s", name.c_str(), who.c_str(),
               security_dir().c_str());
  }
}

DdsParticipant::~DdsParticipant() {
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

namespace {

// "a,b" -> the partitions a and b (robot names and "*" hold no comma).
void add_partitions(fdds::PartitionQosPolicy& policy, const std::string& partitions) {
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = partitions.find(',', start);
    policy.push_back(partitions.substr(start, comma - start).c_str());
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

// The entity of `partition` from `cache`, made by `create(qos)` on first use.
template <typename Entity, typename Qos, typename Create>
Entity* in_partition(std::map<std::string, Entity*>& cache, const std::string& partition, Qos qos,
                     Create create, const char* what) {
  auto found = cache.find(partition);
  if (found != cache.end()) return found->second;
  add_partitions(qos.partition(), partition);
  Entity* entity = create(qos);
  if (entity == nullptr) {
    throw std::runtime_error(std::string("cannot create a DDS ") + what + " in partition '" +
                             partition + "'");
  }
  return cache[partition] = entity;
}

}  // namespace

fdds::Publisher* DdsParticipant::publisher(const std::string& partition) {
  return in_partition(
      publishers_, partition, fdds::PUBLISHER_QOS_DEFAULT,
      [this](const fdds::PublisherQos& q) { return participant_->create_publisher(q); },
      "publisher");
}

fdds::Subscriber* DdsParticipant::subscriber(const std::string& partition) {
  return in_partition(
      subscribers_, partition, fdds::SUBSCRIBER_QOS_DEFAULT,
      [this](const fdds::SubscriberQos& q) { return participant_->create_subscriber(q); },
      "subscriber");
}

std::runtime_error DdsParticipant::refused(const char* what, const std::string& topic,
                                           const std::string& partition) const {
  std::string text =
      std::string("cannot create a ") + what + " on " + topic + " in partition '" + partition + "'";
  if (secure_) {
    text += " (refused by the permissions of security identity '" + identity_ + "' in " +
            security_dir() + "? its grants name the topics and robots it may use)";
  }
  return std::runtime_error(text);
}

void DdsParticipant::Discovery::on_publisher_discovery(
    fdds::DomainParticipant* participant, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
  // Fast DDS reports this participant's own writers too: only remote ones are recorded.
  if (participant != nullptr && info.info.guid().guidPrefix == participant->guid().guidPrefix) {
    return;
  }
  WriterGuid guid{};
  const auto& g = info.info.guid();
  for (std::size_t i = 0; i < 12; ++i) guid[i] = g.guidPrefix.value[i];
  for (std::size_t i = 0; i < 4; ++i) guid[12 + i] = g.entityId.value[i];
  if (info.status == Status::REMOVED_WRITER) {
    writers.removed(guid);
    return;
  }
  // Only the topics of the wire contract: other writers on the domain take no room. A known
  // writer re-announced on another topic is forgotten (writer_partitions.hpp).
  const std::string topic = info.info.topicName().to_string();
  if (!watched_topic(topic)) {
    writers.announced_elsewhere(guid);
    return;
  }
  const std::uint8_t slot = hk::topics::topic_slot(topic);
  std::vector<std::string> names = info.info.m_qos.m_partition.names();
  // A QoS change only narrows a known writer's record (writer_partitions.hpp), whatever its new
  // partitions, and never records an unknown one; a new writer is recorded only if it writes for
  // one of the watched robots.
  if (info.status == Status::CHANGED_QOS_WRITER) {
    writers.narrowed(guid, names, slot);
    return;
  }
  if (!partitions.empty()) {
    // Only the watched robots: a fleet writer's other robots take no room in its record.
    names.erase(std::remove_if(names.begin(), names.end(),
                               [this](const std::string& p) { return partitions.count(p) == 0; }),
                names.end());
    if (names.empty()) return;
  }
  writers.discovered(guid, names, slot);
}

bool DdsParticipant::Discovery::watched_topic(const std::string& topic) const {
  return hk::topics::topic_slot(topic) < hk::topics::kTopicCount &&
         (topics.empty() || topics.count(topic) != 0);
}

// A writer is charged (writer_partitions.hpp) while a reader of a watched topic matches it.
void DdsParticipant::Discovery::on_subscription_matched(
    fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& status) {
  if (reader == nullptr || status.current_count_change == 0 ||
      !watched_topic(reader->get_topicdescription()->get_name())) {
    return;
  }
  WriterGuid guid{};
  for (std::size_t i = 0; i < guid.size(); ++i) guid[i] = status.last_publication_handle.value[i];
  if (status.current_count_change > 0) {
    writers.matched(guid);
  } else {
    writers.unmatched(guid);
  }
}

}  // namespace hk::common
