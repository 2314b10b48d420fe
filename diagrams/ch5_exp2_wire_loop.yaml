# Chapter 5, experiment 2 (thesis §5.4.1, figs. 5.10-5.13): the wire-in-the-loop game. A loop of
# radius 1.5 cm on the end-effector goes along the wire (the demonstrated path) from A to B;
# touching is failure. Four assisted trials with different c_T: the higher c_T, the closer the
# velocity tracking. Environment damping is small and the same as in demonstration.
experiment: ch5_exp2_wire_loop
seed: 0
goal_radius: 0.01
demonstration_environment_damping: 2.0
wire_loop_radius: 0.015     # the loop around the wire (the demonstrated path)

simulation:
  trial_duration: 20.0
  plant_config: {time_step: 0.001}   # Drake's MultibodyPlantConfig: plant and controllers at 1 kHz
  simulator_config:          # Drake's SimulatorConfig: the tank S, whose rate is held over each
    integration_scheme: explicit_euler  # step: Euler integrates it exactly, as RK2 would
    max_step_size: 0.001
    publish_every_time_step: false
  visualization_config:      # Drake's VisualizationConfig: what --meshcat shows
    publish_period: 0.03333
    publish_proximity: false

path_waypoints: [[-0.12, -0.04], [-0.05, 0.02], [0.03, 0.03], [0.10, 0.04]]

patient:
  arm_damping: 2.0
  springs:                   # equilibrium (-0.13, -0.06), 3 N/m in all
    - {anchor: [-0.23, -0.06], stiffness: 1.5, rest_length: 0.0}
    - {anchor: [-0.03, -0.06], stiffness: 1.5, rest_length: 0.0}

therapist: {stiffness: 2500.0, damping: 100.0, max_force: 40.0, cruise_speed: 0.05}

learning:                    # Table 5.1 and M, the arc-length samples
  min_stiffness: 200.0
  max_stiffness: 600.0
  sigma: 0.02
  lim: 0.03
  samples: 100

friction:                    # the robot's joint friction (systems.friction); ASSUMED, the
  coulomb: 0.05              # thesis gives none. Sliding torque, N m
  static: 0.1                # breakaway torque at rest, N m
  stribeck_speed: 0.05       # rad/s over which the breakaway falls to the sliding torque
  smoothing_speed: 0.01      # rad/s below which the sign is smoothed
  viscous: 0.0               # N m s/rad; the URDF's joint damping (0.1) is the viscous part
compare_without_friction: [c_T_20]   # run again friction off (friction_on_off.png)

tank:                        # Table 5.1: c_T = c_N = 20 N s/m, S-bar = 20 J; start full
  tangential_damping: 20.0
  normal_damping: 20.0
  capacity: 20.0
  initial_level: 20.0
  tank_band: 0.05
  power_band: 0.0001
  speed_band: 0.001
  gamma_law: corrected

trials:                      # c_T per trial (N s/m); c_N stays 20
  - {name: c_T_0, start: [-0.12, -0.04], environment_damping: 2.0, tangential_damping: 0.0}
  - {name: c_T_10, start: [-0.12, -0.04], environment_damping: 2.0, tangential_damping: 10.0}
  - {name: c_T_20, start: [-0.12, -0.04], environment_damping: 2.0, tangential_damping: 20.0}
  - {name: c_T_40, start: [-0.12, -0.04], environment_damping: 2.0, tangential_damping: 40.0}

criteria:
  passivity_tolerance_J: 0.001
  max_force_sign_flip_fraction: 0.05   # chatter of commanded and human forces
  all_reach_goal: true
  no_wire_touch: true
  velocity_error_falls_with_tangential_damping: true
