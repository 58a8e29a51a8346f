# Thesis §3.1 storm: TMA spectrum, significant wave height 2.0 m, wind 30 km/h (8.333 m/s),
# fetch 100 km, bottom depth 200 m (the fetch law alone would not give 2.0 m: Hs rescales).
/**:
  ros__parameters:
    ocean:
      spectrum: tma
      significant_wave_height: 2.0    # m
      wind_speed: 8.333               # m/s (30 km/h)
      fetch: 100000.0                 # m (100 km)
      depth: 200.0                    # m
      peak_period: 0.0                # s, 0 = from wind speed and fetch
      jonswap_gamma: 3.3
      spreading: mitsuyasu
      wind_direction: 0.0             # rad
      grid_size: 256
      patch_size: 400.0               # m
      seed: 1
      sea_level: 0.0                  # m
