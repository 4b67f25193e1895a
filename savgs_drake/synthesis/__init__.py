"""Synthesis: the verified H-infinity bisection and each scheme's generalised plant, the H2
bound, designs by name."""
