// replay-out v1 (formats.md §3): one row per control tick of `hesa replay`.
//
// Cells of one side (left_* / right_*):
//   side without a thigh device (LegState::present false): all seven cells empty;
//   angles and flexion velocity: empty while LegState::angles_valid is false;
//   gait_phase: empty unless walking and phase_valid;  walking: 1 or 0;
//   torque_command_nm: always, shortest round-trip decimal (replay determinism, S33).
// Angles are written in degrees (common/units.hpp rad_to_deg, the one conversion).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/fault.hpp"
#include "common/mode.hpp"
#include "common/tick.hpp"
#include "drivers/log/format_error.hpp"
#include "drivers/log/text_io.hpp"

namespace hesa::log {

inline constexpr std::string_view kReplayOutMagic = "# hesa replay-out v1";
inline constexpr std::size_t kReplayOutColumnCount = 17;
inline constexpr std::array<std::string_view, kReplayOutColumnCount> kReplayOutColumns = {
    "t_ns",
    "mode",
    "faults",
    "left_hip_flexion_deg",
    "left_hip_adduction_deg",
    "left_hip_internal_rotation_deg",
    "left_hip_flexion_velocity_deg_s",
    "left_gait_phase",
    "left_walking",
    "left_torque_command_nm",
    "right_hip_flexion_deg",
    "right_hip_adduction_deg",
    "right_hip_internal_rotation_deg",
    "right_hip_flexion_velocity_deg_s",
    "right_gait_phase",
    "right_walking",
    "right_torque_command_nm"};

/// Appends one row (with its `\n`) for `tick` to `line`. Throws std::invalid_argument when a
/// value that must be written is not finite (a controller bug must not become a silent cell).
void append_replay_row(const TickOutput& tick, std::string& line);
/// The row without its `\n`.
std::string format_replay_row(const TickOutput& tick);

/// `faults` cell: names (common/fault.hpp) joined by '|', lowest bit first; "" when none.
std::string format_faults(FaultSet faults);

/// Writes the magic line, the metadata lines, the header, then one row per write().
class ReplayOutWriter {
 public:
  explicit ReplayOutWriter(std::ostream& os,
                           const std::vector<std::pair<std::string, std::string>>& metadata = {});
  void write(const TickOutput& tick);
  void flush();

 private:
  detail::TextOut out_;
  std::string row_;
};

// ---- Reader (tests and tools) ---------------------------------------------------------------

struct ReplaySide {
  bool present = false;  ///< false: all cells of the side were empty
  std::optional<double> hip_flexion_deg;
  std::optional<double> hip_adduction_deg;
  std::optional<double> hip_internal_rotation_deg;
  std::optional<double> hip_flexion_velocity_deg_s;
  std::optional<double> gait_phase;
  bool walking = false;
  double torque_command_nm = 0.0;
  friend bool operator==(const ReplaySide&, const ReplaySide&) = default;
};

struct ReplayRow {
  std::int64_t t_ns = 0;
  Mode mode = Mode::kBoot;
  FaultSet faults;
  std::array<ReplaySide, kSideCount> sides{};  ///< index(Side)
  friend bool operator==(const ReplayRow&, const ReplayRow&) = default;
};

struct ReplayOut {
  Metadata metadata;
  std::vector<std::string> extra_columns;
  std::vector<ReplayRow> rows;
};

/// Strict: known mode and fault names, no duplicate fault, t_ns non-decreasing, a side all
/// empty or with walking and torque filled, the four angle cells all empty or all filled,
/// gait_phase in [0, 1) and only while walking.
ReplayOut read_replay_out(const std::string& path);
ReplayOut read_replay_out_from_string(std::string_view text, std::string source_name);

}  // namespace hesa::log
