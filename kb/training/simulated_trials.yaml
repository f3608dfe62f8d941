# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: 7f3d2c33cd4eb5150b37f1e3c4324969877128e6169cf6ac933cffaa020460aa
trials: 2728
workers: 2
pick_up_trials: 1296
delivery_trials: 1432
