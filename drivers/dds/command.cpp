#include "drivers/dds/command.hpp"

#include <time.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>
#include <thread>

#include "drivers/dds/generated/ExoState.h"
#include "drivers/dds/generated/ExoStatePubSubTypes.h"
#include "drivers/dds/generated/OperatorCommand.h"
#include "drivers/dds/generated/OperatorCommandPubSubTypes.h"

namespace hesa::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

constexpr int kCommandHistory = 256;

fdds::DataWriterQos command_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = kCommandHistory;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = kCommandHistory;
  q.resource_limits().allocated_samples = 16;
  // Unacknowledged commands are re-sent promptly (Fast DDS's default heartbeat is 3 s).
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 20'000'000);
  return q;
}

fdds::DataReaderQos command_reader_qos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = kCommandHistory;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = kCommandHistory;
  q.resource_limits().allocated_samples = 16;
  return q;
}

// Transient-local: an acknowledgement written before this reader was matched on the
// controller's side still arrives (the event writer keeps its last kEventHistory events).
fdds::DataReaderQos ack_reader_qos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  return q;
}

eprosima::fastrtps::Duration_t duration_ms(int ms) {
  return eprosima::fastrtps::Duration_t(ms / 1000,
                                        static_cast<std::uint32_t>(ms % 1000) * 1'000'000u);
}

}  // namespace

struct CommandReceiver::Impl {
  fdds::DomainParticipant* participant = nullptr;
  fdds::TypeSupport type{new msg::OperatorCommandPubSubType()};
  fdds::DataReader* reader = nullptr;
  Handler handler;
  std::atomic<bool> stop{false};
  std::thread thread;

  Impl(const ParticipantConfig& config, Handler h) : handler(std::move(h)) {
    participant = create_participant(config);
    try {
      if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS refused to register the command type");
      }
      fdds::Topic* topic =
          participant->create_topic(kCommandTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
      fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      if (topic == nullptr || sub == nullptr) {
        throw std::runtime_error("Fast DDS refused to create the command topic");
      }
      reader = sub->create_datareader(topic, command_reader_qos());
      if (reader == nullptr) throw std::runtime_error("Fast DDS refused the command reader");
    } catch (...) {
      delete_participant(participant);
      throw;
    }
    thread = std::thread([this] { run(); });
  }
  ~Impl() {
    stop.store(true);
    if (thread.joinable()) thread.join();
    delete_participant(participant);
  }

  void run() {
    msg::OperatorCommand m;
    fdds::SampleInfo info;
    CommandValues v;
    while (!stop.load(std::memory_order_relaxed)) {
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        v.sequence = m.sequence_number();
        v.operator_id = m.operator_id();
        v.command = m.command();
        v.parameters = m.parameters();
        v.sent_ns = m.sent_ns();
        handler(v);
      }
      static_cast<void>(reader->wait_for_unread_message(duration_ms(50)));
    }
  }
};

CommandReceiver::CommandReceiver(const ParticipantConfig& config, Handler handler)
    : impl_(std::make_unique<Impl>(config, std::move(handler))) {}
CommandReceiver::~CommandReceiver() = default;

int CommandReceiver::matched_writers() const {
  fdds::SubscriptionMatchedStatus status;
  impl_->reader->get_subscription_matched_status(status);
  return status.current_count;
}

struct CommandSender::Impl {
  fdds::DomainParticipant* participant = nullptr;
  fdds::TypeSupport command_type{new msg::OperatorCommandPubSubType()};
  fdds::TypeSupport event_type{new msg::FaultEventPubSubType()};
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* acks = nullptr;
  msg::OperatorCommand message;

  explicit Impl(const ParticipantConfig& config) {
    participant = create_participant(config);
    try {
      if (command_type.register_type(participant) != ReturnCode_t::RETCODE_OK ||
          event_type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS refused to register the command and event types");
      }
      fdds::Topic* command_topic = participant->create_topic(
          kCommandTopic, command_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
      fdds::Topic* event_topic = participant->create_topic(kEventTopic, event_type.get_type_name(),
                                                           fdds::TOPIC_QOS_DEFAULT);
      fdds::Publisher* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      if (command_topic == nullptr || event_topic == nullptr || pub == nullptr || sub == nullptr) {
        throw std::runtime_error("Fast DDS refused to create the command and event topics");
      }
      writer = pub->create_datawriter(command_topic, command_writer_qos());
      acks = sub->create_datareader(event_topic, ack_reader_qos());
      if (writer == nullptr || acks == nullptr) {
        throw std::runtime_error("Fast DDS refused the command writer or the event reader");
      }
    } catch (...) {
      delete_participant(participant);
      throw;
    }
  }
  ~Impl() {
    // The last command (a final stop, a heartbeat) is delivered before the writer goes.
    if (writer != nullptr) static_cast<void>(writer->wait_for_acknowledgments(duration_ms(500)));
    delete_participant(participant);
  }
};

CommandSender::CommandSender(const ParticipantConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}
CommandSender::~CommandSender() = default;

bool CommandSender::wait_for_controller(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    fdds::PublicationMatchedStatus p;
    fdds::SubscriptionMatchedStatus s;
    impl_->writer->get_publication_matched_status(p);
    impl_->acks->get_subscription_matched_status(s);
    if (p.current_count > 0 && s.current_count > 0) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool CommandSender::send(const CommandValues& c) {
  msg::OperatorCommand& m = impl_->message;
  m.sequence_number(c.sequence);
  m.operator_id(c.operator_id);
  m.command(c.command);
  m.parameters(c.parameters);
  m.sent_ns(c.sent_ns);
  return impl_->writer->write(&m);
}

bool CommandSender::wait_ack(const std::string& operator_id, std::uint64_t sequence,
                             double timeout_s, CommandAckValues& out) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  msg::FaultEvent e;
  fdds::SampleInfo info;
  for (;;) {
    while (impl_->acks->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || e.kind() != "command" || e.sequence_number() != sequence ||
          e.operator_id() != operator_id) {
        continue;
      }
      out.tick = e.tick();
      out.stamp_ns = e.stamp_ns();
      const std::string& name = e.name();
      const std::size_t space = name.rfind(' ');
      out.command = name.substr(0, space);
      out.accepted = space != std::string::npos && name.substr(space + 1) == "accepted";
      out.sequence = e.sequence_number();
      out.operator_id = e.operator_id();
      out.reason = e.reason();
      out.value = e.value();
      out.threshold = e.threshold();
      return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count();
    static_cast<void>(impl_->acks->wait_for_unread_message(
        duration_ms(static_cast<int>(std::min<long long>(left + 1, 100)))));
  }
}

}  // namespace hesa::dds
