# Thesis §3.4 PID animation: kappa_p = 100, kappa_i = 200, kappa_d = 150; the target moves
# linearly from x = -200 m to x = +200 m over frames 0-500 (25 s at 20 fps) at height 3.0 m
# (the thesis' y-up "pcm_y = 3.0" is our z).  Expect lag, then overshoot.
# Layer after cargo.yaml and a sea, e.g. cargo.yaml + sea_mild.yaml + pid_animation.yaml.
/**:
  ros__parameters:
    ship:
      initial_position: [-200.0, 0.0, 0.0]   # m, centre of mass at the first keyframe
    pid:
      enabled: true
      kp: [100.0, 100.0, 100.0]       # N/m
      ki: [200.0, 200.0, 200.0]       # N/(m s)
      kd: [150.0, 150.0, 150.0]       # N s/m
      mass_normalized: false
      target_velocity: [0.0, 0.0, 0.0]  # m/s
      trajectory_times: [0.0, 25.0]   # s (frames 0 and 500)
      trajectory_positions: [-200.0, 0.0, 3.0, 200.0, 0.0, 3.0]  # m, x y z per keyframe
    control:
      mode: force                     # the thesis experiment: PID force at the COM, no actuators
    hydrodynamics:
      model: thesis                   # the thesis experiment: rho g (eta - z), no radiation
    solver:
      precision: float64              # the thesis experiment: float64 triangle sums
