# Thesis §3.1 flat water: the wave height is 0 m everywhere.
/**:
  ros__parameters:
    ocean:
      spectrum: flat
      significant_wave_height: 0.0    # m
      sea_level: 0.0                  # m, world z of the mean surface
