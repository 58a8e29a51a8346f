# Thesis §3.1 damping variant 3 of 4: angular velocity damping, 0.001 of omega removed each
# solver step; no PID.
/**:
  ros__parameters:
    pid:
      enabled: false
    damping:
      angular: 0.001                  # fraction per solver step
      linear: 0.0                     # 1/s
    control:
      mode: force                     # the thesis experiment: PID force at the COM, no actuators
    hydrodynamics:
      model: thesis                   # the thesis experiment: rho g (eta - z), no radiation
    solver:
      precision: float64              # the thesis experiment: float64 triangle sums
