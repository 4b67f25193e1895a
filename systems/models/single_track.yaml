# Single-track (bicycle) model of the GT for the manoeuvres (SI; ours: the thesis's AutoSim vehicle
# publishes no tyre data). Mass, yaw inertia and axle positions come from vehicle_gt.yaml.
# Cornering stiffnesses per axle (both tyres), about 1.05 / 1.3 kN/deg per tyre, typical of a GT on
# road tyres; with the GT's 57 % front weight they give an understeer gradient of
# 0.17 deg/(m/s^2) (savgs_drake.systems.single_track.SingleTrackModel).
cornering_stiffness_front_N_per_rad: 120000.0
cornering_stiffness_rear_N_per_rad: 150000.0
steering_ratio: 16.0
