# Fast Downward through unified-planning: greedy search with the FF heuristic (Section 2 of the paper).
name: fast_downward
params:
  search: eager(tiebreaking([ff(),g()]))
  time_limit: 30.0
  memory_limit_mb: 4096
  # Keep facts binary, so that negated goals ("no cup touching the table") do not blow up the translator.
  translate_options: [--invariant-generation-max-candidates, "0"]
  learned_predicates: [above, touching]
  # Nesting costs more: the first plan places cups individually, nesting comes on backtracking.
  action_costs: {stack: 2}
  primitives: ${domain.primitives}
  domain: ${domain.pddl}
