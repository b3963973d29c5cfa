#include "drivers/dds/telemetry.hpp"

#include <fastdds/dds/core/condition/WaitSet.hpp>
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
#include <string>

#include "common/units.hpp"
#include "drivers/dds/generated/ExoState.h"
#include "drivers/dds/generated/ExoStatePubSubTypes.h"
#include "drivers/log/event_log.hpp"
#include "drivers/log/replay_out.hpp"

namespace hesa::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

void fill_leg(const LegState& leg, msg::LegState& m) {
  m.present(leg.present);
  m.angles_valid(leg.angles_valid);
  m.hip_flexion_deg(rad_to_deg(leg.hip_flexion_rad));
  m.hip_adduction_deg(rad_to_deg(leg.hip_adduction_rad));
  m.hip_internal_rotation_deg(rad_to_deg(leg.hip_internal_rotation_rad));
  m.hip_flexion_velocity_deg_s(rad_to_deg(leg.hip_flexion_velocity_rad_s));
  m.phase_valid(leg.phase_valid);
  m.gait_phase(leg.gait_phase);
  m.stride_frequency_hz(leg.stride_frequency_hz);
  m.phase_confidence(leg.phase_confidence);
  m.walking(leg.walking);
  m.torque_desired_nm(leg.torque_desired_nm);
  m.torque_command_nm(leg.torque_command_nm);
  m.torque_measured_nm(leg.torque_measured_nm);
  m.drive_temperature_c(leg.drive_temperature_c);
  m.heel_strike(leg.heel_strike);
  m.assist_revision(leg.assist_revision);
}

}  // namespace

void to_message(const TickOutput& t, const LoopStatsValues& loop, msg::ExoState& m) {
  m.tick(t.tick);
  m.stamp_ns(t.stamp_ns);
  m.mode(std::string(mode_name(t.mode)));
  m.faults(t.faults.bits());
  m.fault_names(log::format_faults(t.faults));
  m.limits(t.limits.bits());
  m.drives_enabled(t.drives_enabled);
  fill_leg(t.legs[index(Side::kLeft)], m.left());
  fill_leg(t.legs[index(Side::kRight)], m.right());
  m.loop().overruns(loop.overruns);
  m.loop().wake_latency_median_us(loop.wake_latency_median_us);
  m.loop().wake_latency_max_us(loop.wake_latency_max_us);
  m.loop().step_time_max_us(loop.step_time_max_us);
  m.loop().telemetry_dropped(loop.telemetry_dropped);
}

void to_message(const DeviceHealthValues& h, msg::DeviceHealth& m) {
  m.device(std::string(device_name(h.device)));
  m.tick(h.tick);
  m.stamp_ns(h.stamp_ns);
  m.connected(h.connected);
  m.rate_hz(h.rate_hz);
  m.samples(h.samples);
  m.lost(h.lost);
  m.dropped(h.dropped);
  m.crc_errors(h.crc_errors);
  m.last_sample_age_ms(h.last_sample_age_ms);
  m.stale(h.stale);
}

void to_message(const Event& e, msg::FaultEvent& m) {
  m.tick(e.tick);
  m.stamp_ns(e.stamp_ns);
  m.kind(std::string(log::event_kind_name(e.kind)));
  m.code(e.code);
  m.name(log::event_code_name(e));
  m.side(e.side);
  m.device(e.device);
  m.value(e.value);
  m.threshold(e.threshold);
  m.sequence_number(0);
  m.operator_id(std::string());
  m.reason(std::string());
}

void to_message(const CommandAckValues& a, msg::FaultEvent& m) {
  m.tick(a.tick);
  m.stamp_ns(a.stamp_ns);
  m.kind("command");
  m.code(a.sequence);
  m.name(a.command + (a.accepted ? " accepted" : " refused"));
  m.side(-1);
  m.device(-1);
  m.value(a.value);
  m.threshold(a.threshold);
  m.sequence_number(a.sequence);
  m.operator_id(a.operator_id);
  m.reason(a.reason);
}

namespace {
struct Endpoints {
  fdds::DomainParticipant* participant = nullptr;
  fdds::TypeSupport state_type{new msg::ExoStatePubSubType()};
  fdds::TypeSupport event_type{new msg::FaultEventPubSubType()};
  fdds::TypeSupport health_type{new msg::DeviceHealthPubSubType()};
  fdds::Topic* state_topic = nullptr;
  fdds::Topic* event_topic = nullptr;
  fdds::Topic* health_topic = nullptr;

  explicit Endpoints(const ParticipantConfig& config) {
    participant = create_participant(config);
    if (state_type.register_type(participant) != ReturnCode_t::RETCODE_OK ||
        event_type.register_type(participant) != ReturnCode_t::RETCODE_OK ||
        health_type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      delete_participant(participant);
      throw std::runtime_error("Fast DDS refused to register the telemetry types");
    }
    state_topic =
        participant->create_topic(kStateTopic, state_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    event_topic =
        participant->create_topic(kEventTopic, event_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    health_topic = participant->create_topic(kHealthTopic, health_type.get_type_name(),
                                             fdds::TOPIC_QOS_DEFAULT);
    if (state_topic == nullptr || event_topic == nullptr || health_topic == nullptr) {
      delete_participant(participant);
      throw std::runtime_error("Fast DDS refused to create the telemetry topics");
    }
  }
  ~Endpoints() { delete_participant(participant); }
};

eprosima::fastrtps::Duration_t duration(double s) {
  const auto ns = static_cast<std::int64_t>(s * 1e9);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000));
}

fdds::DataWriterQos state_writer_qos(const StateQos& sq) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  if (!sq.reliable) {
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 8;
    return q;
  }
  // Keep-all: a sample leaves the history only once every reliable reader acknowledged it; a
  // write on a full history waits up to max_blocking_s (telemetry thread) and then fails.
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = duration(sq.max_blocking_s);
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = sq.reliable_history_samples;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = sq.reliable_history_samples;
  q.resource_limits().allocated_samples = sq.reliable_history_samples;
  // Acknowledgements are requested every 20 ms (Fast DDS's default heartbeat is 3 s, far longer
  // than the history lasts at 500 Hz), so a live reader frees the history long before it fills.
  q.reliable_writer_qos().times.heartbeatPeriod = duration(0.02);
  return q;
}
fdds::DataWriterQos health_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 8;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  return q;
}
fdds::DataWriterQos event_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // Transient-local keeps written samples for late joiners: with keep-all that history grew
  // without bound over a long run (every event of the run, acknowledged or not). Keep-last
  // bounds it: a monitor that joins late gets the newest kEventHistory events, a live reliable
  // reader gets every event unless it falls that far behind; the run's event log has them all.
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = static_cast<std::int32_t>(kEventHistory);
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples = static_cast<std::int32_t>(kEventHistory);
  q.resource_limits().max_samples_per_instance = static_cast<std::int32_t>(kEventHistory);
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}
fdds::DataReaderQos state_reader_qos(bool reliable) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  if (!reliable) {
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 256;
    return q;
  }
  // A recording reader: keep-all, so an unread sample is never overwritten; when its history is
  // full it stops acknowledging and the writer waits (flow control) rather than losing samples.
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  return q;
}
fdds::DataReaderQos health_reader_qos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 64;
  return q;
}
fdds::DataReaderQos event_reader_qos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}
}  // namespace

struct TelemetryPublisher::Impl {
  Endpoints endpoints;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* state_writer = nullptr;
  fdds::DataWriter* event_writer = nullptr;
  fdds::DataWriter* health_writer = nullptr;
  msg::ExoState state_msg;
  msg::FaultEvent event_msg;
  msg::DeviceHealth health_msg;
  Impl(const ParticipantConfig& c, const StateQos& sq) : endpoints(c) {
    publisher = endpoints.participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (publisher == nullptr) throw std::runtime_error("Fast DDS refused to create a publisher");
    state_writer = publisher->create_datawriter(endpoints.state_topic, state_writer_qos(sq));
    event_writer = publisher->create_datawriter(endpoints.event_topic, event_writer_qos());
    health_writer = publisher->create_datawriter(endpoints.health_topic, health_writer_qos());
    if (state_writer == nullptr || event_writer == nullptr || health_writer == nullptr) {
      throw std::runtime_error("Fast DDS refused to create the telemetry writers");
    }
  }
  ~Impl() {
    // A reliable reader is owed what was written before the writers go: without this wait the
    // last samples still unacknowledged at shutdown were dropped with the participant (a loaded
    // machine lost the final tick of the live reliable monitor in hesa_run_stalled_subscriber).
    // Bounded, and immediate for best-effort writers; after the control loop has ended.
    for (fdds::DataWriter* w : {state_writer, event_writer, health_writer}) {
      if (w != nullptr) static_cast<void>(w->wait_for_acknowledgments(duration(1.0)));
    }
  }
};

TelemetryPublisher::TelemetryPublisher(const ParticipantConfig& config, const StateQos& state_qos)
    : impl_(std::make_unique<Impl>(config, state_qos)) {}
TelemetryPublisher::~TelemetryPublisher() = default;

bool TelemetryPublisher::publish(const TickOutput& tick, const LoopStatsValues& loop) {
  to_message(tick, loop, impl_->state_msg);
  return impl_->state_writer->write(&impl_->state_msg);
}

bool TelemetryPublisher::publish(const Event& event) {
  to_message(event, impl_->event_msg);
  return impl_->event_writer->write(&impl_->event_msg);
}

bool TelemetryPublisher::publish(const CommandAckValues& ack) {
  to_message(ack, impl_->event_msg);
  return impl_->event_writer->write(&impl_->event_msg);
}

bool TelemetryPublisher::publish(const DeviceHealthValues& health) {
  to_message(health, impl_->health_msg);
  return impl_->health_writer->write(&impl_->health_msg);
}

int TelemetryPublisher::matched_state_readers() const {
  fdds::PublicationMatchedStatus status;
  impl_->state_writer->get_publication_matched_status(status);
  return status.current_count;
}

struct TelemetrySubscriber::Impl {
  Endpoints endpoints;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* state_reader = nullptr;
  fdds::DataReader* event_reader = nullptr;
  fdds::DataReader* health_reader = nullptr;
  Impl(const ParticipantConfig& c, bool reliable_state) : endpoints(c) {
    subscriber = endpoints.participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber == nullptr) throw std::runtime_error("Fast DDS refused to create a subscriber");
    state_reader =
        subscriber->create_datareader(endpoints.state_topic, state_reader_qos(reliable_state));
    event_reader = subscriber->create_datareader(endpoints.event_topic, event_reader_qos());
    health_reader = subscriber->create_datareader(endpoints.health_topic, health_reader_qos());
    if (state_reader == nullptr || event_reader == nullptr || health_reader == nullptr) {
      throw std::runtime_error("Fast DDS refused to create the telemetry readers");
    }
  }
};

TelemetrySubscriber::TelemetrySubscriber(const ParticipantConfig& config, bool reliable_state)
    : impl_(std::make_unique<Impl>(config, reliable_state)) {}
TelemetrySubscriber::~TelemetrySubscriber() = default;

bool TelemetrySubscriber::take_state(msg::ExoState& out, int timeout_ms, WriterId* writer) {
  fdds::SampleInfo info;
  const auto taken = [&] {
    if (impl_->state_reader->take_next_sample(&out, &info) != ReturnCode_t::RETCODE_OK ||
        !info.valid_data) {
      return false;
    }
    if (writer != nullptr) {
      for (std::size_t i = 0; i < writer->size(); ++i)
        (*writer)[i] = info.publication_handle.value[i];
    }
    return true;
  };
  if (taken()) return true;
  const eprosima::fastrtps::Duration_t timeout(
      timeout_ms / 1000, static_cast<std::uint32_t>(timeout_ms % 1000) * 1'000'000u);
  if (!impl_->state_reader->wait_for_unread_message(timeout)) return false;
  return taken();
}

bool TelemetrySubscriber::take_event(msg::FaultEvent& out) {
  fdds::SampleInfo info;
  return impl_->event_reader->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK &&
         info.valid_data;
}

bool TelemetrySubscriber::take_health(msg::DeviceHealth& out) {
  fdds::SampleInfo info;
  return impl_->health_reader->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK &&
         info.valid_data;
}

int TelemetrySubscriber::matched_state_writers() const {
  fdds::SubscriptionMatchedStatus status;
  impl_->state_reader->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace hesa::dds
