# The reverse mapping (Section 3): BFGS over the placed objects' positions, random restarts from
# positive examples until Pr(S|G) >= target or the budget is spent; masks (Eqs. 7-8, each literal
# multiplied by 1 - its strongest mask rather than reduced by it, which keeps it positive) for
# geometric backtracking with a standard deviation of mask_scale x the moved object's size.
# stop_probability: a BFGS run ends once Pr(S|G) reaches it (or it converges);
# patience: restarts after the first valid solution below target; evaluations: objective
# evaluations per request over all its restarts, after which it ends as no_geometry so that the
# driver moves on to another plan (a count, so the same seed gives the same plan however busy the
# machine); time_limit: seconds per request, a safety net only; settle_limit: how far (metres) a
# placed cup that nests in no cup is then lowered onto what is beneath it, where the state holds.
name: bfgs
params:
  restarts: 30
  target: 0.95
  stop_probability: 0.99
  patience: 1
  max_iterations: 60
  evaluations: 600
  gradient_tolerance: 1.0e-5
  time_limit: 20.0
  mask_scale: 0.5
  mask_limit: 0.5
  penetration_weight: 1000000.0
  collision_margin: 0.002
  settle_limit: 0.01
