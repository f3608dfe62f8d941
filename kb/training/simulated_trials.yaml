# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: 546685bc93787e57f7e8499649e4b06db071825b0fd75ef1315a4a0e2ec8ba8d
trials: 2527
workers: 2
pick_up_trials: 1296
delivery_trials: 1231
