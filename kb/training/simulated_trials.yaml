# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: fdd83bd8d0ac625d664c14c671789aa691a60c1bc61b376a3823393eab856d7e
trials: 2491
workers: 2
pick_up_trials: 1296
delivery_trials: 1195
