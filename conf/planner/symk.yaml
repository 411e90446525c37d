# SymK top-k planning through unified-planning: plans with distinct action multisets, cheapest first.
name: symk
params:
  number_of_plans: 16
  max_plans: 64
  time_limit: 30.0
  memory_limit_mb: 4096
  translate_options: [--invariant-generation-max-candidates, "0"]
  learned_predicates: [above, touching]
  action_costs: {stack: 2}
  primitives: ${domain.primitives}
  domain: ${domain.pddl}
