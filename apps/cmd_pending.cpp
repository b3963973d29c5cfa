// Subcommands of the contract whose parts are not built yet. Each moves to its own cmd_*.cpp
// when its issue lands.
#include "apps/command.hpp"

namespace hesa::app {

void register_pending_commands(CLI::App& root, Commands& commands) {
  add_pending(root, commands, "run", "run the controller in real time", "issue 8");
  add_pending(root, commands, "replay", "run the controller over a raw yIMU log", "issue 3");
  add_pending(root, commands, "sim", "closed-loop simulated HESA and fault campaign", "issue 5");
  add_pending(root, commands, "monitor", "live view of DDS telemetry", "issue 8");
  add_pending(root, commands, "calibrate", "fit temperature compensation", "issue 3");
  add_pending(root, commands, "orientation", "orientation filter over an imu-csv file",
              "issue 3");
  add_pending(root, commands, "analyze", "IMU characterisation report", "issue 9");
  add_pending(root, commands, "phase", "gait phase estimator over an angle file", "issue 4");
  add_pending(root, commands, "record", "record raw-log v1 from real devices", "issue 7");
  CLI::App* imu = root.add_subcommand("imu", "yIMU device tools");
  imu->require_subcommand(1);
  add_pending(*imu, commands, "status", "live rates and health per device", "issue 7");
  CLI::App* act = root.add_subcommand("actuators", "hip drive tools");
  act->require_subcommand(1);
  add_pending(*act, commands, "check", "bring each drive up at zero torque and report",
              "issue 6");
}

}  // namespace hesa::app
