# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: 9a22a76d068ea9463f36e459c433a58577df8e97c1d5dd3e29d86481a30b04f2
trials: 2664
workers: 2
pick_up_trials: 1296
delivery_trials: 1368
