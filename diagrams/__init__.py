"""Closed-loop SAVGS scheme builders (installed as savgs_drake.diagrams)."""
