#include "drivers/can/cia402_actuator.hpp"

#include <cstdio>
#include <stdexcept>

#include "common/units.hpp"

namespace hesa::can {

using canopen::Sdo;
using canopen::SdoKind;
namespace co = canopen;
namespace ds = cia402;

// ---- CanopenMaster -----------------------------------------------------------------------------
CanopenMaster::CanopenMaster(CanBus& bus, std::uint8_t host_node_id,
                             std::int64_t heartbeat_period_ms) noexcept
    : bus_(bus), host_node_id_(host_node_id), period_ns_(heartbeat_period_ms * 1'000'000) {}

void CanopenMaster::tick(std::int64_t now_ns) noexcept {
  if (bus_.send(co::encode_sync()) == TxResult::kOk) ++syncs_;
  if (first_ || now_ns >= next_heartbeat_ns_) {
    if (bus_.send(co::encode_heartbeat(host_node_id_, co::NmtState::kOperational)) ==
        TxResult::kOk) {
      ++heartbeats_;
    }
    next_heartbeat_ns_ = (first_ ? now_ns : next_heartbeat_ns_) + period_ns_;
    if (next_heartbeat_ns_ <= now_ns) next_heartbeat_ns_ = now_ns + period_ns_;
    first_ = false;
  }
}

// ---- Cia402Actuator ------------------------------------------------------------------------------
Cia402Actuator::Cia402Actuator(CanBus& bus, const Cia402DriveConfig& drive,
                               const TransmissionConfig& transmission,
                               const ActuatorLimits& limits)
    : drive_(drive),
      transmission_(transmission),
      limits_(limits),
      node_(static_cast<std::uint8_t>(drive.node_id)),
      sdo_timeout_ns_(s_to_ns(drive.sdo_timeout_s)),
      startup_timeout_ns_(s_to_ns(drive.startup_timeout_s)),
      feedback_timeout_ns_(s_to_ns(limits.feedback_timeout_s)),
      heartbeat_timeout_ns_(drive.heartbeat_period_ms * drive.heartbeat_consumer_factor *
                            1'000'000),
      rad_per_count_(2.0 * kPi / static_cast<double>(drive.position_counts_per_rev)),
      book_(bus) {
  if (!co::valid_node(static_cast<std::uint32_t>(drive.node_id))) {
    throw std::invalid_argument("CiA 402 node_id " + std::to_string(drive.node_id) +
                                " outside 1..127 (can.actuators.*.cia402.node_id)");
  }
  if (drive.host_node_id == drive.node_id) {
    throw std::invalid_argument("CiA 402 host_node_id equals the drive's node_id " +
                                std::to_string(drive.node_id));
  }
  if (!limits_and_ratio_positive(limits, transmission) || drive.position_counts_per_rev <= 0) {
    throw std::invalid_argument(
        "Cia402Actuator: torque_max_nm, gear_ratio and position_counts_per_rev must be > 0");
  }
}

void Cia402Actuator::enable(std::int64_t now_ns) noexcept {
  book_.note_time(now_ns);
  book_.start("start-up in progress");
  have_abort_ = false;
  have_emcy_ = false;
  have_status_ = have_motion_ = false;
  fresh_status_ = fresh_motion_ = false;
  heard_heartbeat_ = false;
  last_heartbeat_ns_ = -1;
  drive_state_ = ds::DriveState::kUnknown;
  previous_controlword_ = 0;
  start_ns_ = now_ns;

  // The SDO sequence (see the header).
  std::size_t n = 0;
  steps_[n++] = Sdo{SdoKind::kUploadRequest, ds::kRatedTorque, 0, 0, 0};
  steps_[n++] = Sdo{SdoKind::kDownloadRequest, ds::kModesOfOperation, 0, 1,
                    static_cast<std::uint32_t>(ds::kModeCyclicSynchronousTorque)};
  max_torque_step_ = n;
  steps_[n++] = Sdo{SdoKind::kDownloadRequest, ds::kMaxTorque, 0, 2, 0};  // patched
  steps_[n++] = Sdo{SdoKind::kDownloadRequest, ds::kProducerHeartbeat, 0, 2,
                    static_cast<std::uint32_t>(drive_.heartbeat_period_ms)};
  steps_[n++] = Sdo{SdoKind::kDownloadRequest, ds::kConsumerHeartbeat, 1, 4,
                    (static_cast<std::uint32_t>(drive_.host_node_id) << 16) |
                        static_cast<std::uint32_t>(drive_.heartbeat_period_ms *
                                                   drive_.heartbeat_consumer_factor)};
  std::array<Sdo, co::kMaxPdoMappingSteps> map{};
  for (const co::PdoMapping& m : {ds::rpdo1_mapping(), ds::tpdo1_mapping(), ds::tpdo2_mapping()}) {
    const std::size_t k = co::pdo_mapping_sequence(node_, m, map);
    for (std::size_t i = 0; i < k; ++i) steps_[n++] = map[i];
  }
  steps_[n++] = Sdo{SdoKind::kUploadRequest, ds::kModesOfOperationDisplay, 0, 0, 0};
  readback_max_torque_step_ = n;
  steps_[n++] = Sdo{SdoKind::kUploadRequest, ds::kMaxTorque, 0, 0, 0};
  step_count_ = n;
  step_ = 0;
  phase_ = Phase::kSdo;
  book_.send(co::encode_nmt(co::NmtCommand::kEnterPreOperational, node_), now_ns);
  send_step(now_ns);
}

void Cia402Actuator::send_step(std::int64_t now_ns) noexcept {
  step_sent_ns_ = now_ns;
  book_.send(co::encode_sdo_request(node_, steps_[step_]), now_ns);
}

void Cia402Actuator::send_command(std::uint16_t cw, std::int16_t torque_pm,
                                  std::int64_t now_ns) noexcept {
  book_.send(ds::encode_command_pdo(node_, {cw, torque_pm}), now_ns);
  previous_controlword_ = cw;
  book_.command_sent(now_ns);
}

void Cia402Actuator::fail(ActuatorState state, const char* reason, std::int64_t now_ns) noexcept {
  book_.enter(state, reason);
  if (phase_ == Phase::kEnabling || phase_ == Phase::kRunning) {
    send_command(ds::kCwDisableVoltage, 0, now_ns);  // zero torque, power stage off (S13)
  }
  if (phase_ == Phase::kSdo) phase_ = Phase::kIdle;
}

void Cia402Actuator::disable(std::int64_t now_ns) noexcept {
  book_.note_time(now_ns);
  if (phase_ == Phase::kEnabling || phase_ == Phase::kRunning) {
    send_command(ds::kCwDisableVoltage, 0, now_ns);
  }
  phase_ = Phase::kIdle;
  book_.disabled();
}

void Cia402Actuator::check_timeouts(std::int64_t now_ns) noexcept {
  const ActuatorState s = book_.state();
  if (s == ActuatorState::kDisabled || s == ActuatorState::kNoResponse ||
      s == ActuatorState::kStartFailed) {
    return;
  }
  if (phase_ == Phase::kSdo && now_ns - step_sent_ns_ > sdo_timeout_ns_) {
    fail(ActuatorState::kNoResponse, "no answer to the SDO request within sdo_timeout_s", now_ns);
    return;
  }
  if (phase_ == Phase::kEnabling && now_ns - start_ns_ > startup_timeout_ns_) {
    fail(have_status_ ? ActuatorState::kStartFailed : ActuatorState::kNoResponse,
         have_status_ ? "statusword did not reach operation enabled within startup_timeout_s"
                      : "no TPDO1 (statusword) after NMT start within startup_timeout_s",
         now_ns);
    return;
  }
  if (phase_ == Phase::kEnabling || phase_ == Phase::kRunning) {
    const std::int64_t hb_ref = heard_heartbeat_ ? last_heartbeat_ns_ : start_ns_;
    if (now_ns - hb_ref > heartbeat_timeout_ns_ + (heard_heartbeat_ ? 0 : startup_timeout_ns_)) {
      fail(ActuatorState::kNoResponse, "drive heartbeat lost (consumer timeout, S15)", now_ns);
      return;
    }
  }
  if (phase_ == Phase::kRunning && now_ns - book_.status().last_rx_ns > feedback_timeout_ns_) {
    fail(ActuatorState::kNoResponse, "TPDOs stopped for longer than the feedback timeout", now_ns);
  }
}

void Cia402Actuator::command_torque(double joint_torque_nm, std::int64_t now_ns) noexcept {
  book_.note_time(now_ns);
  check_timeouts(now_ns);
  ActuatorStatus& st = book_.status();
  switch (st.state) {
    case ActuatorState::kDisabled:
    case ActuatorState::kStartFailed:
      return;
    case ActuatorState::kFault:
    case ActuatorState::kNoResponse:
      if (phase_ == Phase::kEnabling || phase_ == Phase::kRunning) {
        send_command(ds::kCwDisableVoltage, 0, now_ns);
      }
      st.last_motor_torque_command_nm = 0.0;
      return;
    case ActuatorState::kStarting:
      if (phase_ == Phase::kEnabling) {
        send_command(ds::enable_step(drive_state_, previous_controlword_), 0, now_ns);
      }
      st.last_motor_torque_command_nm = 0.0;
      return;
    case ActuatorState::kEnabled: break;
  }
  const double motor_nm = transmission_.motor_torque_nm(
      book_.bound_joint_torque(joint_torque_nm, limits_.torque_max_nm));
  bool clamped = false;
  const std::int16_t pm = ds::torque_to_permille(motor_nm, rated_torque_nm_, max_permille_, &clamped);
  if (clamped) ++st.clamped_commands;
  st.last_motor_torque_command_nm = ds::permille_to_torque(pm, rated_torque_nm_);
  send_command(ds::enable_step(drive_state_, previous_controlword_), pm, now_ns);
}

FrameOwner Cia402Actuator::on_sdo(const CanFrame& f, std::int64_t now_ns) noexcept {
  Sdo r;
  const Reject why = co::decode_sdo_response(f, node_, r);
  if (why != Reject::kNone) return book_.reject(f, why);
  if (phase_ != Phase::kSdo) return book_.reject(f, Reject::kUnexpected);
  const Sdo& q = steps_[step_];
  if (r.index != q.index || r.subindex != q.subindex) return book_.reject(f, Reject::kUnexpected);
  book_.accept(f, now_ns);
  if (r.kind == SdoKind::kAbort) {
    last_abort_ = r;
    have_abort_ = true;
    fail(ActuatorState::kStartFailed, "the drive aborted an SDO of the start-up sequence", now_ns);
    return FrameOwner::kAccepted;
  }
  const bool upload = q.kind == SdoKind::kUploadRequest;
  if ((upload && r.kind != SdoKind::kUploadResponse) ||
      (!upload && r.kind != SdoKind::kDownloadResponse)) {
    fail(ActuatorState::kStartFailed, "the drive answered an SDO with the wrong command", now_ns);
    return FrameOwner::kAccepted;
  }
  if (step_ == 0) {  // 0x6076 rated torque, mN·m
    rated_torque_nm_ = static_cast<double>(r.value) * 1e-3;
    if (!(rated_torque_nm_ > 0.0)) {
      fail(ActuatorState::kStartFailed, "rated torque 0x6076 reads 0", now_ns);
      return FrameOwner::kAccepted;
    }
    max_permille_ =
        ds::max_torque_permille(limits_.torque_max_nm / transmission_.ratio(), rated_torque_nm_);
    steps_[max_torque_step_].value = max_permille_;
  } else if (steps_[step_].index == ds::kModesOfOperationDisplay) {
    if (static_cast<std::int8_t>(r.value & 0xFFu) != ds::kModeCyclicSynchronousTorque) {
      fail(ActuatorState::kStartFailed, "0x6061 does not read 10: the drive refused CST mode",
           now_ns);
      return FrameOwner::kAccepted;
    }
  } else if (step_ == readback_max_torque_step_) {
    if ((r.value & 0xFFFFu) != max_permille_) {
      fail(ActuatorState::kStartFailed, "0x6072 reads back another max torque than written",
           now_ns);
      return FrameOwner::kAccepted;
    }
  }
  ++step_;
  if (step_ < step_count_) {
    send_step(now_ns);
  } else {
    book_.send(co::encode_nmt(co::NmtCommand::kStart, node_), now_ns);
    phase_ = Phase::kEnabling;
    start_ns_ = now_ns;  // the controlword sequence gets its own startup_timeout_s
    book_.set_reason("controlword sequence in progress");
  }
  return FrameOwner::kAccepted;
}

FrameOwner Cia402Actuator::handle_frame(const CanFrame& f, std::int64_t now_ns) noexcept {
  book_.note_time(now_ns);
  if (f.extended || f.error) return FrameOwner::kNotMine;
  const std::uint32_t id = f.id;
  if (id == co::sdo_response_id(node_)) return on_sdo(f, now_ns);
  if (id == co::emcy_id(node_)) {
    co::Emergency e;
    const Reject why = co::decode_emcy(f, node_, e);
    if (why != Reject::kNone) return book_.reject(f, why);
    book_.accept(f);
    if (e.error_code != 0) {  // S30: latch with the drive's code; a later reset does not clear
      last_emcy_ = e;
      have_emcy_ = true;
      ActuatorStatus& st = book_.status();
      st.drive_fault = true;
      st.error_code = e.error_code;
      if (st.state != ActuatorState::kDisabled) {
        fail(ActuatorState::kFault, "EMCY from the drive", now_ns);
      }
    }
    return FrameOwner::kAccepted;
  }
  if (id == co::heartbeat_id(node_)) {
    co::NmtState s{};
    const Reject why = co::decode_heartbeat(f, node_, s);
    if (why != Reject::kNone) return book_.reject(f, why);
    book_.count_accepted();
    nmt_state_ = s;
    heard_heartbeat_ = true;
    last_heartbeat_ns_ = now_ns;
    if (phase_ == Phase::kRunning && s != co::NmtState::kOperational &&
        book_.state() == ActuatorState::kEnabled) {
      fail(ActuatorState::kFault, "the drive left NMT operational (its heartbeat says so)", now_ns);
    }
    return FrameOwner::kAccepted;
  }
  if (id == co::tpdo_id(0, node_)) {
    ds::StatusPdo p;
    const Reject why = ds::decode_status_pdo(f, node_, p);
    if (why != Reject::kNone) return book_.reject(f, why);
    const ds::DriveState state = ds::decode_statusword(p.statusword);
    if (state == ds::DriveState::kUnknown) return book_.reject(f, Reject::kOutOfRange);
    book_.accept_reply(f, now_ns);
    status_pdo_ = p;
    have_status_ = true;
    fresh_status_ = true;
    drive_state_ = state;
    if (state == ds::DriveState::kFault || state == ds::DriveState::kFaultReactionActive) {
      if (phase_ == Phase::kRunning || book_.state() == ActuatorState::kEnabled) {
        book_.status().drive_fault = true;
        if (book_.state() != ActuatorState::kFault) {
          fail(ActuatorState::kFault, "statusword shows fault", now_ns);
        }
      }
    } else if (phase_ == Phase::kEnabling && state == ds::DriveState::kOperationEnabled &&
               book_.state() == ActuatorState::kStarting) {
      phase_ = Phase::kRunning;
      book_.enter(ActuatorState::kEnabled, "");
    }
    return FrameOwner::kAccepted;
  }
  if (id == co::tpdo_id(1, node_)) {
    ds::MotionPdo p;
    const Reject why = ds::decode_motion_pdo(f, node_, p);
    if (why != Reject::kNone) return book_.reject(f, why);
    book_.count_accepted();
    motion_pdo_ = p;
    have_motion_ = true;
    fresh_motion_ = true;
    motion_rx_ns_ = now_ns;
    return FrameOwner::kAccepted;
  }
  // Other frames of this node's COB-ID range (e.g. TPDO3/4 we never mapped) are rejected.
  if ((id & 0x7Fu) == node_ && id >= 0x080 && id < 0x780 && id != co::sdo_request_id(node_) &&
      id != co::rpdo_id(0, node_) && (id & ~0x7Fu) != 0x200 && (id & ~0x7Fu) != 0x300 &&
      (id & ~0x7Fu) != 0x400 && (id & ~0x7Fu) != 0x500) {
    return book_.reject(f, Reject::kUnexpected);
  }
  return FrameOwner::kNotMine;
}

ActuatorFeedback Cia402Actuator::feedback(std::int64_t now_ns) noexcept {
  book_.note_time(now_ns);
  const std::int64_t status_rx_ns = book_.status().last_rx_ns;
  ActuatorFeedback fb;
  fb.present = true;
  fb.fresh = fresh_status_ && fresh_motion_;
  fb.stamp_ns = status_rx_ns > motion_rx_ns_ ? motion_rx_ns_ : status_rx_ns;
  if (have_motion_) {
    fb.position_rad =
        transmission_.joint_angle_rad(static_cast<double>(motion_pdo_.position_counts) * rad_per_count_);
    fb.velocity_rad_s = transmission_.joint_velocity_rad_s(
        static_cast<double>(motion_pdo_.velocity_counts_s) * rad_per_count_);
  }
  if (have_status_) {
    fb.torque_nm = transmission_.joint_torque_nm(
        ds::permille_to_torque(status_pdo_.torque_actual_permille, rated_torque_nm_));
  }
  fb.temperature_c = 0.0;  // CiA 402 defines no temperature object (see docs/can.md)
  book_.finish_feedback(fb, book_.state() == ActuatorState::kEnabled &&
                               drive_state_ == ds::DriveState::kOperationEnabled);
  if (fb.fresh) fresh_status_ = fresh_motion_ = false;
  return fb;
}

std::string Cia402Actuator::diagnostic() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "CiA 402 node %u (cia402, SDO 0x%03X/0x%03X, TPDO1 0x%03X, heartbeat 0x%03X): ",
                static_cast<unsigned>(node_), co::sdo_request_id(node_), co::sdo_response_id(node_),
                co::tpdo_id(0, node_), co::heartbeat_id(node_));
  const std::string head = buf;
  std::string s;
  if (phase_ == Phase::kSdo || (book_.state() != ActuatorState::kEnabled && step_ < step_count_ &&
                                step_count_ > 0 && phase_ == Phase::kIdle)) {
    const Sdo& q = steps_[step_ < step_count_ ? step_ : 0];
    std::snprintf(buf, sizeof buf, "start-up step %zu of %zu: SDO %s 0x%04X:%02X; ", step_ + 1,
                  step_count_, q.kind == SdoKind::kUploadRequest ? "upload" : "download", q.index,
                  q.subindex);
    s += buf;
  }
  if (have_abort_) {
    std::snprintf(buf, sizeof buf, "abort code 0x%08X (%s); ", last_abort_.value,
                  co::sdo_abort_text(last_abort_.value).data());
    s += buf;
  }
  if (have_emcy_) {
    std::snprintf(buf, sizeof buf, "EMCY 0x%04X (%s), error register 0x%02X; ",
                  last_emcy_.error_code, co::emcy_class_name(last_emcy_.error_code).data(),
                  last_emcy_.error_register);
    s += buf;
  }
  if (have_status_) {
    std::snprintf(buf, sizeof buf, "statusword 0x%04X (%s); ", status_pdo_.statusword,
                  ds::drive_state_name(drive_state_).data());
    s += buf;
  }
  s += heard_heartbeat_ ? std::string("NMT ") + co::nmt_state_name(nmt_state_).data() + "; "
                        : std::string("no heartbeat heard; ");
  return book_.diagnostic(head.c_str(), s);
}

}  // namespace hesa::can
