# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: d35d61adb71e8a276af55b1879fe0d25f5f03147cec1fad5fbee0f6c7b5f6509
trials: 2728
workers: 2
pick_up_trials: 1296
delivery_trials: 1432
