#include "sim/truth_csv.hpp"

#include <charconv>
#include <ostream>
#include <stdexcept>

#include "common/units.hpp"

namespace hesa::sim {

std::string truth_csv_header() {
  std::string h = "t_ns,walking,speed_m_s,heading_deg";
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    h += "," + s + "_phase," + s + "_walking," + s + "_heel_strike," + s + "_hip_flexion_deg," +
         s + "_hip_adduction_deg," + s + "_hip_internal_rotation_deg," + s +
         "_hip_flexion_velocity_deg_s";
  }
  for (const auto name : kDeviceNames) {
    const std::string d(name);
    h += "," + d + "_qw," + d + "_qx," + d + "_qy," + d + "_qz";
  }
  return h;
}

TruthCsvWriter::TruthCsvWriter(std::ostream& os,
                               const std::vector<std::pair<std::string, std::string>>& metadata)
    : os_(os) {
  buffer_.reserve(1 << 17);
  buffer_ += kTruthMagic;
  buffer_ += '\n';
  for (const auto& [k, v] : metadata) buffer_ += "# " + k + ": " + v + "\n";
  buffer_ += truth_csv_header();
  buffer_ += '\n';
}

namespace {

void put_fixed(std::string& out, double v, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  out.append(buf, r.ptr);
}

void put_int(std::string& out, std::int64_t v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

void TruthCsvWriter::write(const TruthRow& row) {
  std::string& b = buffer_;
  put_int(b, row.t_ns);
  b += row.walking ? ",1," : ",0,";
  put_fixed(b, row.speed_m_s, 4);
  b += ',';
  put_fixed(b, rad_to_deg(row.heading_rad), 4);
  for (const LegTruth& leg : row.legs) {  // left, right (Side order)
    b += ',';
    if (leg.walking) put_fixed(b, leg.phase, 5);
    b += leg.walking ? ",1," : ",0,";
    b += leg.heel_strike ? '1' : '0';
    b += ',';
    put_fixed(b, rad_to_deg(leg.hip_flexion_rad), 4);
    b += ',';
    put_fixed(b, rad_to_deg(leg.hip_adduction_rad), 4);
    b += ',';
    put_fixed(b, rad_to_deg(leg.hip_internal_rotation_rad), 4);
    b += ',';
    put_fixed(b, rad_to_deg(leg.hip_flexion_velocity_rad_s), 3);
  }
  for (const Quat& q : row.segment_to_world) {
    for (double v : {q.w(), q.x(), q.y(), q.z()}) {
      b += ',';
      put_fixed(b, v, 8);
    }
  }
  b += '\n';
  if (b.size() >= (1 << 16)) {
    os_.write(b.data(), static_cast<std::streamsize>(b.size()));
    b.clear();
  }
}

void TruthCsvWriter::flush() {
  os_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
  os_.flush();
  if (!os_) throw std::runtime_error("truth file: write failed (disk full or file closed)");
}

namespace {
std::string quat_text(const Quat& q) {
  std::string s;
  for (double v : {q.w(), q.x(), q.y(), q.z()}) {
    if (!s.empty()) s += ' ';
    put_fixed(s, v, 9);
  }
  return s;
}
}  // namespace

std::vector<std::pair<std::string, std::string>> truth_metadata(const Generator& g,
                                                                std::uint64_t seed) {
  std::vector<std::pair<std::string, std::string>> m;
  m.emplace_back("scenario", g.scenario().name);
  m.emplace_back("seed", std::to_string(seed));
  std::string rate;
  put_fixed(rate, g.config().rate_hz, 3);
  m.emplace_back("rate_hz", rate);
  m.emplace_back("hip_angles", "ISB intrinsic Z-X-Y, thigh relative to torso, left mirrored");
  m.emplace_back("quaternions", "segment to world (w x y z), world z up");
  for (std::size_t i = 0; i < kDeviceCount; ++i) {
    const auto id = static_cast<DeviceId>(i);
    const DeviceMounting& mnt = g.sensor(id).mounting();
    m.emplace_back("chip1_to_segment_" + std::string(device_name(id)), quat_text(mnt.chip1_to_segment));
    m.emplace_back("chip2_to_chip1_" + std::string(device_name(id)), quat_text(mnt.chip2_to_chip1));
  }
  return m;
}

}  // namespace hesa::sim
