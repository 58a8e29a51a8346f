# Thesis §3.7 art-directed storm: lower fluid density (900 kg/m^3) weakens the waves' push,
# a strong PID velocity damper (kappa_d = 1000 N s/m, target speed 0) and light angular damping
# (0.0001 per solver step).  Layer after cargo.yaml + sea_storm.yaml.
/**:
  ros__parameters:
    density: 900.0                    # kg/m^3
    pid:
      enabled: true
      kp: [0.0, 0.0, 0.0]             # N/m
      ki: [0.0, 0.0, 0.0]             # N/(m s)
      kd: [1000.0, 1000.0, 1000.0]    # N s/m
      mass_normalized: false
      target_velocity: [0.0, 0.0, 0.0]  # m/s
    damping:
      angular: 0.0001                 # fraction per solver step
      linear: 0.0                     # 1/s
    control:
      mode: force                     # the thesis experiment: PID force at the COM, no actuators
    hydrodynamics:
      model: thesis                   # the thesis experiment: rho g (eta - z), no radiation
    solver:
      precision: float64              # the thesis experiment: float64 triangle sums
