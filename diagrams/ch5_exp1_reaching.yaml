# Chapter 5, experiment 1 (thesis §5.4.1, figs. 5.7-5.9): point-to-point reaching with a
# spring-array patient whose equilibrium is near A. One demonstration (the therapist drags the
# robot to B); assistance from five release points, with environment damping that was
# absent in the demonstration (the thesis's "high damping"; its value is chosen below).
# Units: SI. Table 5.1 parameters.
experiment: ch5_exp1_reaching
seed: 0
goal_radius: 0.01
demonstration_environment_damping: 0.0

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
compare_without_friction: [release_A]   # run again friction off (friction_on_off.png)

tank:                        # Table 5.1: c_T = c_N = 20 N s/m, S-bar = 20 J; start full
  tangential_damping: 20.0
  normal_damping: 20.0
  capacity: 20.0
  initial_level: 20.0
  tank_band: 0.05
  power_band: 0.0001
  speed_band: 0.001
  gamma_law: corrected

# The environment damping b (absent in the demonstration) is not given by the thesis. With
# F_pot supplying the demonstrated force, the speed settles near (c_T + b_arm)/(c_T + b_arm + b)
# of the demonstrated one: 3 N s/m (0.15 N at 50 mm/s, 16-75 % of the demonstrated tangential
# force of 0.2-0.95 N) lets c_T = 20 bring it within 20 % (the thesis: it converges to the
# demonstrated velocity, fig. 5.9a); 40 N s/m would hold it near a third.
trials:                      # five release points
  - {name: release_A, start: [-0.12, -0.04], environment_damping: 3.0}
  - {name: release_right, start: [-0.10, -0.04], environment_damping: 3.0}
  - {name: release_up, start: [-0.12, -0.02], environment_damping: 3.0}
  - {name: release_down, start: [-0.13, -0.06], environment_damping: 3.0}
  - {name: release_far, start: [-0.09, -0.07], environment_damping: 3.0}

criteria:
  passivity_tolerance_J: 0.001
  max_force_sign_flip_fraction: 0.05   # chatter of commanded and human forces
  all_reach_goal: true
  final_speed_within: 0.2             # last third of the reach: within 20 % of demonstrated
