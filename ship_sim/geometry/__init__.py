"""Geometry shared by every layer: rotations (numpy and numba) and triangle-mesh cleaning."""
