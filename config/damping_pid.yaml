# Thesis §3.1 damping variant 2 of 4: the PID as a velocity damper -- target speed 0,
# kappa_d = 10 N s/m, kappa_p = kappa_i = 0 (the position and integral terms have no effect).
/**:
  ros__parameters:
    pid:
      enabled: true
      kp: [0.0, 0.0, 0.0]             # N/m
      ki: [0.0, 0.0, 0.0]             # N/(m s)
      kd: [10.0, 10.0, 10.0]          # N s/m
      mass_normalized: false
      target_velocity: [0.0, 0.0, 0.0]  # m/s, world
    damping:
      angular: 0.0
      linear: 0.0                     # 1/s
    control:
      mode: force                     # the thesis experiment: PID force at the COM, no actuators
    hydrodynamics:
      model: thesis                   # the thesis experiment: rho g (eta - z), no radiation
    solver:
      precision: float64              # the thesis experiment: float64 triangle sums
