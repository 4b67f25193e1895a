"""Studies: runs of the schemes, the designs they use, the damper calibration, the chapter
reproductions, parallel execution. They compute and return data."""
