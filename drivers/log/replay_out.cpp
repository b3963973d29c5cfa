#include "drivers/log/replay_out.hpp"

#include <charconv>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "common/units.hpp"

namespace hesa::log {
namespace {

void append_int(std::string& s, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_number(std::string& s, double v, const TickOutput& tick, std::string_view column) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument("replay-out writer: tick " + std::to_string(tick.tick) + " (t_ns " +
                                std::to_string(tick.stamp_ns) + "): " + std::string(column) +
                                " is not finite");
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_faults(std::string& s, FaultSet faults) {
  bool first = true;
  for_each_fault(faults, [&](Fault f) {
    if (!first) s.push_back('|');
    s.append(fault_name(f));
    first = false;
  });
}

}  // namespace

std::string format_faults(FaultSet faults) {
  std::string s;
  append_faults(s, faults);
  return s;
}

void append_replay_row(const TickOutput& tick, std::string& line) {
  append_int(line, tick.stamp_ns);
  line.push_back(',');
  line.append(mode_name(tick.mode));
  line.push_back(',');
  append_faults(line, tick.faults);
  for (std::size_t side = 0; side < kSideCount; ++side) {
    const LegState& leg = tick.legs[side];
    const std::size_t c = 3 + 7 * side;  // first column of this side
    if (!leg.present) {
      line.append(",,,,,,,");
      continue;
    }
    if (leg.angles_valid) {
      const std::array<double, 4> deg = {
          rad_to_deg(leg.hip_flexion_rad), rad_to_deg(leg.hip_adduction_rad),
          rad_to_deg(leg.hip_internal_rotation_rad), rad_to_deg(leg.hip_flexion_velocity_rad_s)};
      for (std::size_t i = 0; i < 4; ++i) {
        line.push_back(',');
        append_number(line, deg[i], tick, kReplayOutColumns[c + i]);
      }
    } else {
      line.append(",,,,");
    }
    line.push_back(',');
    if (leg.walking && leg.phase_valid) {
      append_number(line, leg.gait_phase, tick, kReplayOutColumns[c + 4]);
    }
    line.append(leg.walking ? ",1," : ",0,");
    append_number(line, leg.torque_command_nm, tick, kReplayOutColumns[c + 6]);
  }
  line.push_back('\n');
}

std::string format_replay_row(const TickOutput& tick) {
  std::string s;
  append_replay_row(tick, s);
  s.pop_back();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Writer

ReplayOutWriter::ReplayOutWriter(std::ostream& os,
                                 const std::vector<std::pair<std::string, std::string>>& metadata)
    : out_(os) {
  out_.text(kReplayOutMagic);
  out_.end_line();
  for (const auto& [key, val] : metadata) {
    bool ok = !key.empty() && val.find_first_of("\r\n") == std::string::npos;
    for (char ch : key) {
      ok = ok && ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                  (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' || ch == '.');
    }
    if (!ok) {
      throw std::invalid_argument("replay-out writer: metadata key '" + key +
                                  "' is not [A-Za-z0-9_.-]+ or its value spans lines");
    }
    out_.text("# ");
    out_.text(key);
    out_.text(": ");
    out_.text(val);
    out_.end_line();
  }
  for (std::size_t i = 0; i < kReplayOutColumnCount; ++i) {
    if (i > 0) out_.ch(',');
    out_.text(kReplayOutColumns[i]);
  }
  out_.end_line();
  row_.reserve(512);
}

void ReplayOutWriter::write(const TickOutput& tick) {
  row_.clear();
  append_replay_row(tick, row_);  // throws before anything reaches the stream
  row_.pop_back();
  out_.text(row_);
  out_.end_line();
}

void ReplayOutWriter::flush() { out_.flush(); }

// ---------------------------------------------------------------------------------------------
// Reader

namespace {

ReplayOut read_replay(detail::LineSource& src) {
  detail::Preamble pre =
      detail::read_preamble(src, kReplayOutMagic, kReplayOutColumns, "replay-out v1");
  ReplayOut f;
  f.metadata = std::move(pre.metadata);
  f.extra_columns = std::move(pre.extra_columns);
  std::string_view line;
  bool have = false;
  std::int64_t last = 0;
  for (;;) {
    do {
      if (!src.next(line)) return f;
    } while (!line.empty() && line.front() == '#');
    if (line.empty()) src.fail_line("empty line; expected a data row (remove blank lines)");
    detail::CsvRow row(line, src, pre.columns);
    ReplayRow r;
    r.t_ns = row.int64_cell(row.take());
    if (have && r.t_ns < last) {
      row.fail("backwards time: t_ns " + std::to_string(r.t_ns) + " is before the previous row's " +
               std::to_string(last) + "; rows must come in non-decreasing t_ns");
    }
    const std::string_view mode = row.take();
    bool mode_ok = false;
    for (std::size_t i = 0; i < kModeCount; ++i) {
      if (kModeNames[i] == mode) {
        r.mode = static_cast<Mode>(i);
        mode_ok = true;
      }
    }
    if (!mode_ok) {
      row.fail("unknown mode " + detail::quote_cell(mode) +
               "; expected boot, calibrating, standby, assist or fault");
    }
    std::string_view faults = row.take();
    while (!faults.empty()) {
      const std::size_t bar = faults.find('|');
      const std::string_view name = faults.substr(0, bar);
      std::size_t bit = kFaultBitCount;
      for (std::size_t i = 0; i < kFaultBitCount; ++i) {
        if (kFaultNames[i] == name) bit = i;
      }
      if (bit == kFaultBitCount) {
        row.fail("unknown fault name " + detail::quote_cell(name) +
                 "; expected names of common/fault.hpp joined by '|'");
      }
      const auto fault = static_cast<Fault>(1ull << bit);
      if (r.faults.test(fault)) row.fail("fault " + detail::quote_cell(name) + " listed twice");
      r.faults.set(fault);
      if (bar == std::string_view::npos) break;
      faults.remove_prefix(bar + 1);
      if (faults.empty()) row.fail("empty fault name after '|'");
    }
    for (std::size_t side = 0; side < kSideCount; ++side) {
      const std::size_t c = 3 + 7 * side;
      std::array<std::string_view, 7> cells;
      std::size_t empty = 0;
      for (auto& cell : cells) {
        cell = row.take();
        if (cell.empty()) ++empty;
      }
      ReplaySide& s = r.sides[side];
      if (empty == cells.size()) continue;  // no thigh device on this side
      s.present = true;
      std::size_t angle_empty = 0;
      for (std::size_t i = 0; i < 4; ++i) angle_empty += cells[i].empty() ? 1 : 0;
      if (angle_empty != 0 && angle_empty != 4) {
        std::size_t i = 0;
        while (!cells[i].empty()) ++i;
        row.fail_at(c + i,
                    "empty angle cell while other angle cells of the side are filled; "
                    "expected all four empty (angles not valid) or all filled");
      }
      if (angle_empty == 0) {
        s.hip_flexion_deg = row.double_cell(cells[0], false, c);
        s.hip_adduction_deg = row.double_cell(cells[1], false, c + 1);
        s.hip_internal_rotation_deg = row.double_cell(cells[2], false, c + 2);
        s.hip_flexion_velocity_deg_s = row.double_cell(cells[3], false, c + 3);
      }
      s.walking = row.int_in_range(cells[5], 0, 1, "walking flag", c + 5) == 1;
      if (!cells[4].empty()) {
        const double phase = row.double_cell(cells[4], false, c + 4);
        if (!s.walking) {
          row.fail_at(c + 4, "gait phase given while walking is 0; expected an empty cell");
        }
        if (!(phase >= 0.0 && phase < 1.0)) {
          row.fail_at(c + 4, detail::quote_cell(cells[4]) + " is outside [0, 1)");
        }
        s.gait_phase = phase;
      }
      s.torque_command_nm = row.double_cell(cells[6], false, c + 6);
    }
    for (std::size_t i = 0; i < f.extra_columns.size(); ++i) (void)row.take();
    row.finish();
    have = true;
    last = r.t_ns;
    f.rows.push_back(r);
  }
}

}  // namespace

ReplayOut read_replay_out(const std::string& path) {
  detail::LineSource src;
  src.open_file(path);
  return read_replay(src);
}

ReplayOut read_replay_out_from_string(std::string_view text, std::string source_name) {
  detail::LineSource src;
  src.open_memory(text, std::move(source_name));
  return read_replay(src);
}

}  // namespace hesa::log
