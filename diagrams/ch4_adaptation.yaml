# Chapter 4's TNVIC across repetitions (the thesis's future work, its conclusion items 2-3;
# docs/adaptation.md): the therapist's demonstrations are learned once, then each session
# repeats the TNVIC-assisted gap game with a patient who changes from one repetition to the
# next, and between repetitions the law scales each segment's k_T, k_N (within [floor, 1] of
# the learned stiffness) from the error made there.
# Units: SI (m, s, N, N/m). The game, the patient, the therapist, learning and the TNVIC are
# those of ch4_tnvic_gaps.yaml.
experiment: ch4_adaptation
seed: 0
demonstrations: 5        # cooperative therapist + patient trials (thesis: 5)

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

criteria:                # the gap game's own criteria are not checked here
  patient_alone_fails: false
  assisted_all_succeed: false
  max_k: 8

repetitions: 20          # per session

# The patient's own effort at full strength (the practising patient: the TENS patient above,
# its wrong intent and tremor scaled by its impairment, plus this grip towards mu(t)).
voluntary: {stiffness: 150.0, damping: 10.0, max_force: 4.0}

law:                     # s+ = clip(f s + g max(e/delta - 1, 0), floor, 1), delta = 2 sigma
  forgetting: 0.85
  gain: 0.5
  deadband_sigmas: 2.0
  segments: 6            # equal parts of the learned movement's time
  floor: 0.05

sessions:
  - {name: learner, patient: {kind: learner, retention: 0.98, learning_rate: 0.3}}
  - name: learner_fixed              # the same learner, every repetition at the learned stiffness
    patient: {kind: learner, retention: 0.98, learning_rate: 0.3}
    adapt: false
  - name: tiring
    patient: {kind: tiring, fatigue_per_repetition: 0.03, rest_every: 10, recovery: 0.6}
  - name: slacker_slow_law           # relaxes slower than the slacker slacks
    patient: {kind: slacker, impairment: 0.3, slacking: 0.6, effort_rate: 0.3}
    law: {forgetting: 0.99, gain: 0.5, deadband_sigmas: 2.0, segments: 6, floor: 0.05}
  - name: slacker_fast_law           # relaxes faster
    patient: {kind: slacker, impairment: 0.3, slacking: 0.6, effort_rate: 0.3}
    law: {forgetting: 0.6, gain: 0.5, deadband_sigmas: 2.0, segments: 6, floor: 0.05}

adaptation_criteria:
  max_assistance_ratio: 0.5   # the learner's last five repetitions: at most half the first five's
  min_success_rate: 0.95
  min_rise_share: 0.5         # the tiring patient: assistance up by more than half its impairment
