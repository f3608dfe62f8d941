# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: aacf544d058ab1780d7913ee74cc8e5d587970571886e689e747a72906a9712b
trials: 2526
workers: 2
pick_up_trials: 1296
delivery_trials: 1230
