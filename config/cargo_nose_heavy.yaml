# Thesis §3.6: the cargo ship painted nose-heavy, so it trims by the head.
# Layer after cargo.yaml.
/**:
  ros__parameters:
    ship:
      weights: nose_heavy             # painted per-vertex weights (thesis 2.21-2.23)
    control:
      mode: force                     # the thesis experiment: PID force at the COM, no actuators
    hydrodynamics:
      model: thesis                   # the thesis experiment: rho g (eta - z), no radiation
    solver:
      precision: float64              # the thesis experiment: float64 triangle sums
