# Chapter 5's fields across repetitions (the thesis's future work, its conclusion items 2-3;
# docs/adaptation.md): the therapist's demonstrations are learned once as a potential field
# and a velocity field, then each session repeats the assisted reach with a patient who
# changes from one repetition to the next, and between repetitions the law scales each path
# segment's potential-field force and c_T (within [floor, 1] of what was learned) from the
# error made there.
# Units: SI (m, s, N, N/m). Path, learning, tank and friction are those of
# ch5_exp1_reaching.yaml; the patient is stronger there (see below).
experiment: ch5_adaptation
seed: 0
goal_radius: 0.01
demonstrations: 3        # the deadband is their spread, so at least 2

simulation:
  trial_duration: 9.0
  plant_config: {time_step: 0.001}   # Drake's MultibodyPlantConfig: plant and controllers at 1 kHz
  simulator_config:          # Drake's SimulatorConfig: the tank S, whose rate is held over each
    integration_scheme: explicit_euler  # step: Euler integrates it exactly, as RK2 would
    max_step_size: 0.001
    publish_every_time_step: false
  visualization_config:      # Drake's VisualizationConfig: what --meshcat shows
    publish_period: 0.03333
    publish_proximity: false

path_waypoints: [[-0.12, -0.04], [-0.05, 0.02], [0.03, 0.03], [0.10, 0.04]]

# The patient at its full impairment (m = 1): springs that pull it back towards (-0.13, -0.06)
# with 10 N/m in all (ch5_exp1_reaching: 3), 2.5 N at B. The impairment scales their stiffness.
patient:
  arm_damping: 2.0
  springs:
    - {anchor: [-0.23, -0.06], stiffness: 5.0, rest_length: 0.0}
    - {anchor: [-0.03, -0.06], stiffness: 5.0, rest_length: 0.0}
max_patient_force: 10.0    # N, F_P,max

therapist:
  stiffness: 2500.0
  damping: 100.0
  max_force: 40.0
  cruise_speed: 0.05
  variability:             # from one demonstration to the next
    free: 0.004            # m, std of the normal offset along the path
    timing: 0.15           # relative spread of the therapist's speed

learning:                    # Table 5.1 and M, the arc-length samples
  min_stiffness: 200.0
  max_stiffness: 600.0
  sigma: 0.02
  lim: 0.03
  samples: 100

friction:                    # the robot's joint friction, as ch5_exp1_reaching (ASSUMED)
  coulomb: 0.05
  static: 0.1
  stribeck_speed: 0.05
  smoothing_speed: 0.01
  viscous: 0.0

tank:                        # Table 5.1: c_T = c_N = 20 N s/m, S-bar = 20 J; start full
  tangential_damping: 20.0
  normal_damping: 20.0
  capacity: 20.0
  initial_level: 20.0
  tank_band: 0.05
  power_band: 0.0001
  speed_band: 0.001
  gamma_law: corrected

trials:                      # the reach every repetition repeats
  - {name: repetition, start: [-0.12, -0.04], environment_damping: 3.0}

criteria:
  passivity_tolerance_J: 0.001

repetitions: 20          # per session

# The patient's own effort at full strength: towards the movement it was shown, the learned
# velocity field: damping x (xd(x) - xdot) and, near the target where xd fades,
# hold_stiffness towards it (fully within Lim/2, fading out by Lim); limited to max_force.
voluntary: {damping: 60.0, hold_stiffness: 300.0, max_force: 4.0}

law:                     # s+ = clip(f s + g max(e/delta - 1, 0), floor, 1), delta = 2 sigma
  forgetting: 0.85
  gain: 0.5
  deadband_sigmas: 2.0
  segments: 5            # equal parts of the path's arc length
  floor: 0.05

sessions:
  - {name: learner, patient: {kind: learner, retention: 0.98, learning_rate: 0.3}}
  - name: tiring
    patient: {kind: tiring, fatigue_per_repetition: 0.03, rest_every: 10, recovery: 0.6}
  - name: slacker_slow_law           # relaxes slower than the slacker slacks
    patient: {kind: slacker, impairment: 0.3, slacking: 0.6, effort_rate: 0.3}
    law: {forgetting: 0.99, gain: 0.5, deadband_sigmas: 2.0, segments: 5, floor: 0.05}
  - name: slacker_fast_law           # relaxes faster
    patient: {kind: slacker, impairment: 0.3, slacking: 0.6, effort_rate: 0.3}
    law: {forgetting: 0.6, gain: 0.5, deadband_sigmas: 2.0, segments: 5, floor: 0.05}

adaptation_criteria:
  max_assistance_ratio: 0.5
  min_success_rate: 0.95
  min_rise_share: 0.5
