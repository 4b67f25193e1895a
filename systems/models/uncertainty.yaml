# The uncertainty of the robust analysis (savgs_drake.linear.uncertainty, `savgs-drake robust`): each
# block a named physical parameter with its range, SI. Ours: the thesis states no ranges; the payload
# and damper boxes are the ones the robustness tables simulate (chapters 5-7: payload 0..+20 % of the
# sprung mass, dampers x0.8..1.2), the rest stated below.
payload_share: [0.0, 0.2]
# Added sprung mass, a share of the car's sprung mass (the quarter car: of the corner's), at the
# sprung centre of mass as the Drake car takes it (savgs_drake.params.varied_vehicle). Nominal 0.
payload_radius_of_gyration_m:
  # A payload spread over the cabin and the boot adds inertia about the centre of mass: the payload
  # mass x these radii squared (ours: a driver and passengers 0.4 m either side of the centre line,
  # and boot and rear seats up to 1.1 m behind it). 0 takes the payload as a point mass (the Drake
  # car's), which removes the two inertia blocks.
  roll: 0.4
  pitch: 1.1
damper_scale: [0.8, 1.2]
# x each damper's coefficient (each corner's its own block). Nominal 1.
tyre_stiffness_scale: [0.9, 1.1]
# x each tyre's radial stiffness (inflation pressure and wear; ours). Nominal 1.
inner_loop_lag_hz: [12.0, 25.0]
# The inner position loop seen as a first-order lag: its corner frequency (the synthesis plants use
# 17.8 Hz, seed 6.2.2's W_lp). Together with the delay below, one complex block per actuator.
loop_delay_s: [0.0, 0.003]
# The sampled loop's delay (the designs carry 1.5 ms; 0..3 ms covers a step of 1 ms and up to
# two samples of computation).
