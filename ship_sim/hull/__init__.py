"""The hull (thesis §2.1, §2.3, §2.4): loading, built-in hulls, mass, hydrostatics, rest pose."""
