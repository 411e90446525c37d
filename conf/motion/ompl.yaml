# The OMPL motion planner (plugins/ompl): see tampkit_plugins.ompl.params.OmplParams.
# Any OMPL geometric planner by name: RRTConnect, RRT, RRTstar, PRM, BITstar, ...
name: ompl
params:
  planner: RRTConnect
  time_limit: 1.0        # seconds per free motion
  simplify_time: 1.0     # safety net on shortcutting per motion (the shortcuts count decides)
  shortcuts: 10          # deterministic shortcut attempts per path
  via_height: 0.12       # metres above the higher end for the via points tried before OMPL
  clearance: 0.01        # metres kept, where possible, from the obstacles a motion does not handle
  resolution: 0.02       # radians between collision checks along an edge
  top_grasp_yaws: [0.0, 90.0, 45.0, 135.0]
  side_grasps: true
  approach_distance: 0.08
  lift_distance: 0.08
