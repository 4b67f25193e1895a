"""Analysis of the plant and of runs: kinematics and equivalent properties, trims, hardpoint
calibration, metrics, actuator limits and logging."""
