# Thesis §3.1 mild sea: Ochi-Hubble spectrum, significant wave height 0.54 m (the default sea).
/**:
  ros__parameters:
    ocean:
      spectrum: ochi
      significant_wave_height: 0.54   # m (4 sqrt(m0))
      ochi_parameters: []             # [] = the most-probable family from the wave height
      spreading: mitsuyasu
      wind_direction: 0.0             # rad, waves travel towards +x
      grid_size: 256                  # FFT cells per side
      patch_size: 400.0               # m, side of the periodic patch
      seed: 1
      sea_level: 0.0                  # m
