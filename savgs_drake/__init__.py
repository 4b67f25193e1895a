"""savgs-drake: SAVGS controller design and testing on Drake."""
__version__ = "0.1.0"
