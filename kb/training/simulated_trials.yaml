# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: aea865ba2b8b291beb1f7cdf44cfccc9bbe9bd61d2e1d4f2ae992dbf0fdc227a
trials: 2664
workers: 2
pick_up_trials: 1296
delivery_trials: 1368
