#include "mrac/dds/participant.hpp"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>

#include "mrac/dds/joint_filter.hpp"
#include "user_data_locator.hpp"

namespace mrac::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

Result<void> load_profile_file(const std::string& path) {
  if (path.empty()) {
    return fail("no DDS profile file given (expected e.g. deploy/dds/loopback.xml)");
  }
  std::ifstream file(path);
  if (!file.good()) {
    return fail("DDS profile '" + path +
                "' is missing or unreadable; refusing to start, because Fast DDS would fall "
                "back to its builtin transports with multicast");
  }
  // Never pick up a DEFAULT_FASTRTPS_PROFILES.xml from the working directory.
  setenv("SKIP_DEFAULT_XML", "1", 1);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    return fail("DDS profile '" + path + "' is not a valid Fast DDS XML profile file");
  }
  return {};
}

/// The dds.sec.* properties of Fast DDS's builtin plugins (PKI-DH, Access-Permissions,
/// AES-GCM-GMAC) for `files`.
void apply_security(const SecurityFiles& files, fdds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  const auto add = [&properties](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add(auth + "identity_ca", "file://" + files.identity_ca);
  add(auth + "identity_certificate", "file://" + files.identity_certificate);
  add(auth + "private_key", "file://" + files.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add(access + "permissions_ca", "file://" + files.permissions_ca);
  add(access + "governance", "file://" + files.governance);
  add(access + "permissions", "file://" + files.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

Participant::Participant(ParticipantConfig config) : config_(std::move(config)) {}

Result<std::unique_ptr<Participant>> Participant::create(ParticipantConfig config) {
  if (config.domain_id > kMaxDomainId) {
    return fail("DDS domain id " + std::to_string(config.domain_id) + " is out of range [0, " +
                std::to_string(kMaxDomainId) + "]");
  }
  if (auto loaded = load_profile_file(config.profile_file); !loaded) {
    return std::unexpected(loaded.error());
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return fail("DDS profile '" + config.profile_file + "' has no participant profile '" +
                kParticipantProfile + "'");
  }
  if (qos.transport().use_builtin_transports) {
    return fail("DDS profile '" + config.profile_file +
                "' enables Fast DDS builtin transports (useBuiltinTransports must be false)");
  }
  auto user_data = user_data_transport(qos, config.profile_file);
  if (!user_data) {
    return std::unexpected(user_data.error());
  }
  qos.name(config.name);
  if (config.security) {
    apply_security(*config.security, qos);
  }

  std::unique_ptr<Participant> self(new Participant(std::move(config)));
  self->shm_user_data_ = *user_data == UserDataTransport::kShm;
  Participant* raw = self.get();
  self->listener_ = std::make_unique<DiscoveryListener>([raw](const DiscoveredParticipant& p) {
    {
      std::lock_guard lock(raw->names_mutex_);
      if (p.alive) {
        raw->names_[p.guid_prefix_bytes] = p.name;
      } else {
        raw->names_.erase(p.guid_prefix_bytes);
      }
      const std::uint64_t key = participant_key(p.guid_prefix_bytes.data());
      raw->known_.update(key, p.alive);
      for (const auto& watched : raw->watched_) {
        if (watched->name() == p.name) {
          watched->update(key, p.alive);
        }
      }
    }
    if (raw->config_.on_participant_discovered) {
      raw->config_.on_participant_discovered(p);
    }
  });
  auto created = create_participant(static_cast<fdds::DomainId_t>(self->config_.domain_id), qos,
                                    *user_data, self->listener_.get());
  if (!created) {
    std::string why = created.error().message;
    if (const auto& files = self->config_.security) {
      why += " with DDS Security role '" + files->role + "' (" + files->identity_certificate +
             ", " + files->permissions + ", " + files->governance +
             "): a certificate not of identity CA " + files->identity_ca +
             " or expired, or a document not signed by permissions CA " + files->permissions_ca +
             " (check with deploy/security/make-pki --check)";
    }
    return fail("cannot create a DDS participant on domain " +
                std::to_string(self->config_.domain_id) + " with profile '" +
                self->config_.profile_file + "': " + why);
  }
  self->participant_ = *created;
  // On every participant: a writer can filter for a reader only with the reader's filter
  // class registered (Fast DDS 2.9.1 also needs an infinite writer lease; see joint_filter.hpp).
  if (self->participant_->register_content_filter_factory(
          kJointFilterClass, &JointFilterFactory::instance()) != ReturnCode_t::RETCODE_OK) {
    return fail(std::string("cannot register the DDS content filter ") + kJointFilterClass);
  }
  self->publisher_ = self->participant_->create_publisher(self->publisher_qos(""));
  self->subscriber_ = self->participant_->create_subscriber(self->subscriber_qos(""));
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    return fail("cannot create the DDS publisher/subscriber entities");
  }
  return self;
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    participant_->unregister_content_filter_factory(kJointFilterClass);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

Result<fdds::Topic*> Participant::topic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard lock(topics_mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    return it->second;
  }
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    return fail("cannot register DDS type '" + type.get_type_name() + "'");
  }
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    return fail("cannot create DDS topic '" + name + "'");
  }
  topics_.emplace(name, topic);
  return topic;
}

Result<fdds::TopicDescription*> Participant::filtered_topic(
    const std::string& topic_name, fdds::TypeSupport type, const std::string& expression,
    const std::vector<std::string>& parameters, const std::string& filter_class) {
  auto base = topic(topic_name, std::move(type));
  if (!base) {
    return std::unexpected(base.error());
  }
  std::string name = topic_name + "|" + filter_class + "|" + expression;
  for (const auto& p : parameters) {
    name += "|" + p;
  }
  std::lock_guard lock(topics_mutex_);
  if (auto it = filtered_.find(name); it != filtered_.end()) {
    return it->second;
  }
  auto* filtered = participant_->create_contentfilteredtopic(
      "mrac_filtered_" + std::to_string(filtered_.size()) + "_" + topic_name, *base, expression,
      parameters, filter_class.empty() ? FASTDDS_SQLFILTER_NAME : filter_class.c_str());
  if (filtered == nullptr) {
    return fail("cannot create a content filter '" + expression + "' on topic '" + topic_name +
                "'");
  }
  filtered_.emplace(name, filtered);
  return filtered;
}

Result<fdds::Publisher*> Participant::publisher(const std::string& partition) {
  if (partition.empty()) {
    return publisher_;
  }
  std::lock_guard lock(topics_mutex_);
  if (auto it = partition_publishers_.find(partition); it != partition_publishers_.end()) {
    return it->second;
  }
  auto* entity = participant_->create_publisher(publisher_qos(partition));
  if (entity == nullptr) {
    return fail("cannot create a DDS publisher in partition '" + partition + "'");
  }
  partition_publishers_.emplace(partition, entity);
  return entity;
}

Result<fdds::Subscriber*> Participant::subscriber(const std::string& partition) {
  if (partition.empty()) {
    return subscriber_;
  }
  std::lock_guard lock(topics_mutex_);
  if (auto it = partition_subscribers_.find(partition); it != partition_subscribers_.end()) {
    return it->second;
  }
  auto* entity = participant_->create_subscriber(subscriber_qos(partition));
  if (entity == nullptr) {
    return fail("cannot create a DDS subscriber in partition '" + partition + "'");
  }
  partition_subscribers_.emplace(partition, entity);
  return entity;
}

fdds::PublisherQos Participant::publisher_qos(const std::string& partition) const {
  const auto transport = shm_user_data_ ? UserDataTransport::kShm : UserDataTransport::kAll;
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  if (partition.empty() && !shm_user_data_) {
    return qos;
  }
  // The default partition too, see TopicQos::partition; under "shm" the namespaced ones too.
  for (const auto& name : writer_partitions(transport, partition)) {
    qos.partition().push_back(name.c_str());
  }
  return qos;
}

fdds::SubscriberQos Participant::subscriber_qos(const std::string& partition) const {
  const auto transport = shm_user_data_ ? UserDataTransport::kShm : UserDataTransport::kAll;
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& name : reader_partitions(transport, partition)) {
    if (!name.empty()) {
      qos.partition().push_back(name.c_str());
    }
  }
  return qos;
}

Result<fdds::DataWriterQos> Participant::writer_qos(const TopicQos& qos) const {
  fdds::DataWriterQos out;
  const std::string profile = std::string(preset_name(qos.preset)) + "_writer";
  if (publisher_->get_datawriter_qos_from_profile(profile, out) != ReturnCode_t::RETCODE_OK) {
    return fail("DDS profile '" + config_.profile_file + "' has no data_writer profile '" +
                profile + "'");
  }
  apply(qos, out);
  if (config_.security) {
    out.data_sharing().off();  // data-sharing bypasses the security plugins
  }
  return out;
}

Result<fdds::DataReaderQos> Participant::reader_qos(const TopicQos& qos) const {
  fdds::DataReaderQos out;
  const std::string profile = std::string(preset_name(qos.preset)) + "_reader";
  if (subscriber_->get_datareader_qos_from_profile(profile, out) != ReturnCode_t::RETCODE_OK) {
    return fail("DDS profile '" + config_.profile_file + "' has no data_reader profile '" +
                profile + "'");
  }
  apply(qos, out);
  if (config_.security) {
    out.data_sharing().off();
  }
  return out;
}

std::string Participant::participant_name(const std::array<std::uint8_t, 12>& guid_prefix) const {
  std::lock_guard lock(names_mutex_);
  const auto it = names_.find(guid_prefix);
  return it == names_.end() ? std::string() : it->second;
}

const NamedPeers& Participant::watch_name(const std::string& name) {
  std::lock_guard lock(names_mutex_);
  for (const auto& watched : watched_) {
    if (watched->name() == name) {
      return *watched;
    }
  }
  auto& peers = *watched_.emplace_back(std::make_unique<NamedPeers>(name));
  for (const auto& [prefix, known] : names_) {
    if (known == name) {
      peers.update(participant_key(prefix.data()), true);
    }
  }
  return peers;
}

std::vector<AnnouncedLocator> Participant::announced_locators() const {
  std::vector<AnnouncedLocator> out;
  const auto qos = participant_->get_qos();
  const auto& builtin = qos.wire_protocol().builtin;
  for (const auto& l : builtin.metatrafficUnicastLocatorList) {
    out.push_back(describe_locator("metatraffic_unicast", l));
  }
  for (const auto& l : builtin.metatrafficMulticastLocatorList) {
    out.push_back(describe_locator("metatraffic_multicast", l));
  }
  for (const auto& l : qos.wire_protocol().default_unicast_locator_list) {
    out.push_back(describe_locator("default_unicast", l));
  }
  for (const auto& l : qos.wire_protocol().default_multicast_locator_list) {
    out.push_back(describe_locator("default_multicast", l));
  }
  return out;
}

}  // namespace mrac::dds
