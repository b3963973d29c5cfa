#include "drivers/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hesa::can {

// The pure header mirrors the kernel's error-class bits; these make a mismatch a build error.
static_assert(kErrTxTimeout == CAN_ERR_TX_TIMEOUT && kErrLostArbitration == CAN_ERR_LOSTARB &&
              kErrController == CAN_ERR_CRTL && kErrProtocol == CAN_ERR_PROT &&
              kErrTransceiver == CAN_ERR_TRX && kErrAck == CAN_ERR_ACK &&
              kErrBusOff == CAN_ERR_BUSOFF && kErrBusError == CAN_ERR_BUSERROR &&
              kErrRestarted == CAN_ERR_RESTARTED);
static_assert(kErrCtrlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW &&
              kErrCtrlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              kErrCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING &&
              kErrCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              kErrCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
              kErrCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE && kErrCtrlActive == CAN_ERR_CRTL_ACTIVE);
static_assert(kMaxDataBytes == CAN_MAX_DLEN);

namespace {
[[noreturn]] void fail(const std::string& iface, const char* call, int err) {
  std::string what = "SocketCAN interface '" + iface + "': " + call + " failed: " +
                     std::strerror(err);
  if (err == ENODEV) {
    what += " (no such interface: create it, e.g. `ip link add dev " + iface +
            " type vcan && ip link set up " + iface + "`)";
  } else if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
    what += " (this kernel has no CAN support: load can and can-raw, or run the kernel tests "
            "in the guest, scripts/guest/run-in-uml.sh)";
  } else if (err == ENETDOWN) {
    what += " (interface is down: `ip link set up " + iface + "`)";
  }
  throw std::runtime_error(what);
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

SocketCanBus::SocketCanBus(const SocketCanOptions& o) : interface_(o.interface) {
  if (o.interface.empty() || o.interface.size() >= IFNAMSIZ) {
    throw std::runtime_error("SocketCAN: interface name '" + o.interface +
                             "' is empty or longer than " + std::to_string(IFNAMSIZ - 1));
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | SOCK_NONBLOCK, CAN_RAW);
  if (fd_ < 0) fail(interface_, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno);
  try {
    const unsigned index = ::if_nametoindex(o.interface.c_str());
    if (index == 0) fail(interface_, "if_nametoindex", errno);
    const int own = o.receive_own ? 1 : 0;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) != 0) {
      fail(interface_, "setsockopt(CAN_RAW_RECV_OWN_MSGS)", errno);
    }
    const can_err_mask_t err_mask = o.error_frames ? CAN_ERR_MASK : 0;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
      fail(interface_, "setsockopt(CAN_RAW_ERR_FILTER)", errno);
    }
    set_filters(o.filters.data(), o.filters.size());
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      fail(interface_, "bind", errno);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

void SocketCanBus::set_filters(const CanFilter* filters, std::size_t count) {
  if (count > kMaxFilters) {
    throw std::invalid_argument("SocketCAN '" + interface_ + "': " + std::to_string(count) +
                                " filters, at most " + std::to_string(kMaxFilters));
  }
  can_filter f[kMaxFilters];
  for (std::size_t i = 0; i < count; ++i) {
    // Standard data frames only: the EFF and RTR bits are part of the compare.
    f[i].can_id = filters[i].id & CAN_SFF_MASK;
    f[i].can_mask = (filters[i].mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (count == 0) {  // accept all data frames
    f[0].can_id = 0;
    f[0].can_mask = 0;
    count = 1;
  }
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, f,
                   static_cast<socklen_t>(sizeof(can_filter) * count)) != 0) {
    fail(interface_, "setsockopt(CAN_RAW_FILTER)", errno);
  }
}

TxResult SocketCanBus::send(const CanFrame& frame) noexcept {
  if (frame.length > CAN_MAX_DLEN) {
    ++counters_.tx_errors;
    last_errno_ = EINVAL;
    return TxResult::kError;
  }
  can_frame k{};
  k.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  if (frame.remote) k.can_id |= CAN_RTR_FLAG;
  if (frame.error) k.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  k.len = frame.length;
  std::memcpy(k.data, frame.data.data(), frame.length);
  const ssize_t n = ::send(fd_, &k, sizeof k, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof k)) {
    ++counters_.tx_frames;
    return TxResult::kOk;
  }
  last_errno_ = n < 0 ? errno : EIO;
  if (last_errno_ == ENOBUFS || last_errno_ == EAGAIN) {
    ++counters_.tx_queue_full;
    return TxResult::kQueueFull;
  }
  ++counters_.tx_errors;
  return TxResult::kError;
}

bool SocketCanBus::receive(CanFrame& out, std::int64_t timeout_ns) noexcept {
  const std::int64_t deadline = timeout_ns > 0 ? monotonic_ns() + timeout_ns : 0;
  for (;;) {
    can_frame k{};
    const ssize_t n = ::recv(fd_, &k, sizeof k, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof k)) {
      CanFrame f;
      f.stamp_ns = monotonic_ns();
      f.length = k.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : k.len;
      std::memcpy(f.data.data(), k.data, f.length);
      if ((k.can_id & CAN_ERR_FLAG) != 0) {
        f.error = true;
        f.id = k.can_id & CAN_ERR_MASK;
        ++counters_.rx_error_frames;
        const BusState before = state_;
        state_ = next_bus_state(state_, f);
        if (state_ == BusState::kBusOff && before != BusState::kBusOff) ++counters_.bus_off_events;
        if ((f.id & kErrController) != 0 && (f.data[1] & kErrCtrlRxOverflow) != 0) {
          ++counters_.rx_dropped;
        }
        continue;
      }
      f.extended = (k.can_id & CAN_EFF_FLAG) != 0;
      f.remote = (k.can_id & CAN_RTR_FLAG) != 0;
      f.id = k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      state_ = note_data_frame(state_);
      ++counters_.rx_frames;
      out = f;
      return true;
    }
    if (n >= 0) {  // short read: not a classic CAN frame
      last_errno_ = EIO;
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      last_errno_ = errno;
      return false;
    }
    if (timeout_ns <= 0) return false;
    const std::int64_t left = deadline - monotonic_ns();
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(left / 1'000'000'000),
                      static_cast<long>(left % 1'000'000'000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r == 0) return false;
    if (r < 0 && errno != EINTR) {
      last_errno_ = errno;
      return false;
    }
  }
}

}  // namespace hesa::can
