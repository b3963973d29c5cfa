# HESA default device file: torso + two thigh yIMUs (dual-chip) and two hip drives, all on the
# built-in simulation backends, so it runs anywhere without hardware.
# Every key is documented in docs/config.md (`hesa config schema` prints the same list).
# Validate a file with: hesa config check config/hesa.yaml
hesa_config_version: 1          # device-file format version; this build reads 1

wearer:
  mass_kg: 75.0                 # body mass of the wearer
  height_m: 1.75                # standing height of the wearer

control:
  rate_hz: 500                  # control loop rate; tick period T = 2 ms

devices:
  torso:
    source: simulated           # simulated | serial | i2c
    chips: 2                    # dual-chip yIMU
    accel_range_g: 4            # +/- 4 g full scale
    gyro_range_dps: 500         # +/- 500 deg/s full scale
    chip2_rotation_xyz_deg: [180, 0, 0]  # chip 2 turned 180 deg about chip 1's x axis
  thigh_left:
    source: simulated
    chips: 2
    accel_range_g: 4
    gyro_range_dps: 500
    chip2_rotation_xyz_deg: [180, 0, 0]
  thigh_right:
    source: simulated
    chips: 2
    accel_range_g: 4
    gyro_range_dps: 500
    chip2_rotation_xyz_deg: [180, 0, 0]

# The supervisor's limits: SAFETY.md's defaults. Every key is required (no default-filling).

actuators:
  can_interface: vcan0          # SocketCAN interface (a virtual bus by default)
  left_hip:
    protocol: simulated         # simulated | ak_mit | cia402
    can_node_id: 1              # CAN node id of the drive
    gear_ratio: 9.0             # AK80-9: 9:1
    direction: 1                # +1: positive drive torque flexes the hip
    zero_offset_deg: 0.0        # drive angle at the calibrated hip zero
    model: ak80_9               # ak80_9 | ak60_6 | ak70_10 | ak10_9
  right_hip:
    protocol: simulated
    can_node_id: 2
    gear_ratio: 9.0
    direction: -1               # mirror-mounted: positive drive torque extends the right hip
    zero_offset_deg: 0.0
    model: ak80_9

telemetry:
  enabled: true                 # publish telemetry over DDS
  domain_id: 0                  # DDS domain id (tests use their own)
  transport: shm_and_loopback   # never leaves this machine unless set to network

recording:
  enabled: false                # record a raw log of every run
  directory: recordings         # where recordings go
