# Chapter 5, experiment 3 (thesis §5.4.2, figs. 5.14-5.18): a TENS patient in the wire loop.
# Tremor in x2 during section 1 of the path, none in section 2; one demonstration. With
# K_min/K_max = 200/600 the loop touches the wire; with 600/1800 it does not. The energy tank
# fills in section 1 (dissipating the tremor) and drains in section 2 (active tracking).
experiment: ch5_exp3_tens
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
  tremor:                    # TENS on in section 1 only: a sinusoid along x2 while x1 < -0.01
    amplitude: 8.0
    frequency: 1.5
    direction: [0.0, 1.0]
    active_below_x1: -0.01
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

tank:                        # Table 5.1: c_T = c_N = 20 N s/m, S-bar = 20 J; start full
  tangential_damping: 20.0
  normal_damping: 20.0
  capacity: 20.0
  initial_level: 1.0        # low, to watch it fill in section 1 and drain in section 2
  tank_band: 0.05
  power_band: 0.0001
  speed_band: 0.001
  gamma_law: corrected

# The patient's arm adds 15 N s/m of damping in section 1 and, tired, 40 N s/m in section 2
# (x1 >= -0.01; not given by the thesis): slower there than demonstrated, the velocity field
# assists and spends the tank. With 15 N s/m in section 2 too, the tank falls there by only
# 6-13 mJ: it can fall by at most c_T x demonstrated speed x section-2 length (~0.11 J).
trials:
  - {name: K_200_600, start: [-0.12, -0.04], environment_damping: 15.0,
     section_2_environment_damping: 40.0, stiffness_scale: 1.0}
  - {name: K_600_1800, start: [-0.12, -0.04], environment_damping: 15.0,
     section_2_environment_damping: 40.0, stiffness_scale: 3.0}

criteria:
  passivity_tolerance_J: 0.001
  max_force_sign_flip_fraction: 0.05   # chatter of commanded and human forces
  first_touches_last_does_not: true
  tank_fills_then_drains: true
  min_tank_rise_J: 0.1       # in section 1, by more than this in both trials
  min_tank_drop_J: 0.01      # in section 2, by more than this in both trials
