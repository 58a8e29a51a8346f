"""Reproducible experiments built on the library (no ROS)."""
