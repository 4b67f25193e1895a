# The GT as a vehicle (issue 23; ours unless marked: the thesis's AutoSim vehicle publishes none
# of this). Body, corners, springs, dampers and vertical tyres stay in vehicle_gt.yaml and the
# corner files; the Magic Formula tyres in tyre_mf_205_60r15.yaml. SI units.
tyre_file: tyre_mf_205_60r15.yaml
wheel:
  mass_kg: 22.0                 # wheel and tyre, taken out of the corner's unsprung mass (kept)
  spin_inertia_kg_m2: 1.2       # about the axle: about m R^2 / 2 for the GT's 0.341 m radius
  rolling_radius_loss: 0.333    # R_e = R - loss x tyre deflection (a third: the usual estimate)
steering:
  ratio: 16.0                   # steering wheel / road wheel, at the straight ahead
  ackermann_fraction: 0.5       # 0 parallel steer, 1 full Ackermann (inner wheel more)
  stiffness_Nm_per_rad: 8000.0  # rack and column compliance, at each wheel's kingpin
  damping_Nms_per_rad: 60.0
  max_road_wheel_angle_deg: 35.0
powertrain:                     # rear drive through an open differential (equal torques)
  max_power_W: 350000.0
  max_wheel_torque_Nm: 4000.0   # both rear wheels together, at the wheels
brakes:
  front_fraction: 0.68          # of the brake torque; ideal at 0.8 g with the GT's CM: 0.70
  max_torque_Nm: 12000.0        # all four wheels together
  speed_knee_rad_per_s: 0.5     # brake torque x tanh(wheel speed / knee): smooth at a stop
  abs_slip_on: 0.08             # anti-lock, ours: release from 8 % braking slip (the MF set's
  abs_slip_band: 0.04           #   Fx peaks near 10-12 %), fully released at 12 %
  abs_min_speed_m_per_s: 2.0    # off below ~7 km/h, as real systems are
aerodynamics:
  air_density_kg_per_m3: 1.2
  drag_area_m2: 0.62            # Cd A: 0.31 x 2.0 m^2
  lift_area_front_m2: 0.05      # Cl A at the front axle (positive lifts)
  lift_area_rear_m2: 0.03
  centre_of_pressure_height_m: 0.45   # where the drag acts, above the ground
