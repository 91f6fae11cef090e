# Default scenario: exo12 standing on both feet under joint-space PD (with stance gravity
# compensation), pushed forward at the phantom's centre of mass.
# World frame: x forward, y left, z up (SI units).
name: stand_push
robot: exo12
duration: 3.0                 # [s] after settling
control:
  period: 0.001               # 1 kHz control
  substeps: 1                 # physics steps per control period
stance:
  layout: side_by_side
  width: 0.22                 # distance between sole centres [m]
  settle_time: 0.5            # [s] simulated before t = 0
controller:
  type: joint_pd
  kp: 800.0                   # [N m/rad]
  kd: 40.0                    # [N m s/rad]
  gravity_compensation: true
pushes:
  - body: phantom
    point: [0.0, 0.0, 0.0]    # phantom centre of mass, body frame [m]
    force: [100.0, 0.0, 0.0]  # forward [N]
    start: 1.0                # [s]
    duration: 0.15            # [s] -> 15 N s
fall:
  min_base_height: 0.5        # [m]
