# Chapter 4: TNVIC assistance in the gap game (thesis §4.3, figs. 4.7-4.10), in simulation.
# Units: SI (m, s, N, N/m). World frame: the play area is centred on the origin; the robot's
# base is 0.45 m behind it (models/quanser_rehab.urdf).
experiment: ch4_tnvic_gaps
# robot: {model: my_arm.urdf, end_effector_frame: tool}  # your own planar robot instead of
#   the Quanser (a URDF/SDFormat path relative to this file, or a package:// URL)
seed: 0
demonstrations: 5        # cooperative therapist + patient trials (thesis: 5)
assisted_trials: 3       # TNVIC-assisted trials (thesis: 3)
patient_alone_trials: 3  # the patient alone, no robot force (thesis: 3)
worst_case_force: 10.0   # N, along the four T-N diagonals (fig. 4.10)

simulation:
  trial_duration: 14.0   # s
  plant_config:              # Drake's MultibodyPlantConfig: plant and controllers at 1 kHz
    time_step: 0.001
    use_sampled_output_ports: false  # the plant reads each Python input once per step
  simulator_config:          # Drake's SimulatorConfig: the continuous states (PID integrals)
    integration_scheme: explicit_euler
    max_step_size: 0.001
    publish_every_time_step: false
  visualization_config:      # Drake's VisualizationConfig: what --meshcat shows
    publish_period: 0.03333
    publish_proximity: false

game:
  start: [-0.16, -0.06]  # A
  goal: [0.16, 0.04]     # B
  goal_radius: 0.01
  cursor_radius: 0.005   # the end-effector's disc on the screen
  gaps:
    C: {centre: [-0.06, 0.03], wall_angle_deg: 90.0, width: 0.06, wall_length: 0.06}
    D: {centre: [0.05, -0.015], wall_angle_deg: 45.0, width: 0.04, wall_length: 0.06}
  # The therapist's corrective path A -> C -> D -> B (straight through each gap).
  path_waypoints:
    - [-0.16, -0.06]
    - [-0.13, 0.01]
    - [-0.08, 0.03]
    - [-0.06, 0.03]
    - [-0.04, 0.03]
    - [0.02, 0.0125]
    - [0.05, -0.015]
    - [0.07, -0.035]
    - [0.12, -0.02]
    - [0.16, 0.04]

patient:                 # TENS patient (section 4.3.1): aims at a wrong goal B', tremor
  wrong_goal: [0.14, 0.075]   # B'
  intent_gain: 60.0      # N/m towards B'
  max_intent_force: 6.0  # N
  arm_damping: 8.0       # N s/m
  muscle_stiffness: 0.0  # N/m towards the rest posture (A)
  max_force: 10.0        # N, F_P,max
  tremor: {amplitude: 2.0, frequency: 4.0, frequency_spread: 0.1, direction: [0.0, 1.0]}

therapist:
  stiffness: 2500.0      # N/m towards the corrective reference
  damping: 100.0         # N s/m
  max_force: 40.0        # N
  cruise_speed: 0.06     # m/s
  gap_speed_ratio: 0.4   # slower through the gaps
  variability:           # std of the trial-to-trial normal offset, m
    free: 0.012
    gaps: 0.001
    after_last_gap: 0.002
    gap_width: 0.03      # m of path over which the therapist is careful at a gap
    timing: 0.05         # relative spread of the therapist's speed

learning:
  sample_period: 0.01    # s between the samples fed to EM
  k_min: 1
  k_max: 12
  covariance: exact      # or "thesis" for (3.16)
  # BIC counts samples 0.3 s apart as independent (lfd_drake.learning.gmm): K = 7, the
  # thesis's. Estimated from the demonstrations (0.94 s) it gives K = 4-5, with which the
  # assisted trials graze a wall in 5 of 20 seeds.
  bic_correlation_time: 0.3

tnvic:                   # Table 4.1
  time_constant: 0.15    # s (tau)
  max_stiffness: 1800.0  # N/m (k_max)
  max_patient_force: 10.0  # N (F_P,max)

controller:              # task-space PID that tracks the TNVIC's desired position
  pid: {proportional: 4000.0, integral: 20000.0, derivative: 120.0}
  max_force: 40.0        # N, command limit
  workspace_lower: [-0.25, -0.15]
  workspace_upper: [0.25, 0.15]

criteria:                # what "passed" in result.json means
  patient_alone_fails: true
  assisted_all_succeed: true
  # The thesis saw one contact in four worst-case trials (fig. 4.10), a rate: at 1 in 4 a
  # seed has 3 or 4 contacts with probability 5 %, so a seed passes with at most 2.
  worst_case_max_total_wall_contacts: 2
  max_force_sign_flip_fraction: 0.05   # chatter of commanded and human forces
  max_k: 8                   # BIC's K near the thesis's 7 (not checked on a user's model)
