"""SAVGS corner and vehicle Drake Systems (installed as savgs_drake.systems)."""
