# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: 408b4cd634949415b2afbf10287762f4f8b2bee0866fb55bbaec4595c604dfcf
trials: 2491
workers: 2
pick_up_trials: 1296
delivery_trials: 1195
