# Thesis §3.1 damping variant 1 of 4: hydrostatic forces only.
/**:
  ros__parameters:
    pid:
      enabled: false
    damping:
      angular: 0.0                    # fraction of omega removed per solver step
      linear: 0.0                     # 1/s
    control:
      mode: force                     # the thesis experiment: PID force at the COM, no actuators
    hydrodynamics:
      model: thesis                   # the thesis experiment: rho g (eta - z), no radiation
    solver:
      precision: float64              # the thesis experiment: float64 triangle sums
