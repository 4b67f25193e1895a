# A look-ahead road sensor on the car's nose, one per side (issue 22, ours: no thesis value; a
# bumper-mounted laser or camera height sensor). It reads the road height look_ahead_m ahead of
# the front wheels' contact, the reading latency_s old when it arrives, with white noise of
# noise_rms_m per 1 ms sample. SI units.
look_ahead_m: 2.5      # 90 ms ahead at 100 km/h
latency_s: 0.01        # sensing and processing: the reading is 10 ms old
noise_rms_m: 0.001     # 1 mm per sample
noise_seed: 7919       # added to the road's seed
