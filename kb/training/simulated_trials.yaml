# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: e59c4df4a87fd59e2a8b9e5330fff39c5194d47146a3ea762095da5a71c0f75c
trials: 2725
workers: 2
pick_up_trials: 1296
delivery_trials: 1429
