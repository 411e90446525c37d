# SAPIEN physics on the CPU (plugin tampkit_plugins.sapien_sim): executes every step of the
# geometric plan and fails it on unplanned contact, a cup that tips or falls, or a pose off the plan.
# Every parameter has a default (see SapienParams in plugins/sapien_sim/params.py); override any:
#   tampkit +robot=kuka +scene=tray_a simulator.params.grasp=attach simulator.params.timestep=0.002
# Main keys: timestep (while the robot knocks an object), object_timestep (while it touches one or
# objects move), robot_timestep (while only the robot moves), solver_position_iterations, friction,
# grasp (friction | attach), nest_offset, position_tolerance, max_tilt, fall_drop,
# contact_interval, settle_max_seconds, track_interval, robot_track_interval (the animation's robot).
name: sapien
params: {}
