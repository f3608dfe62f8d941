# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: d3fda0f322ec937b490b088b854504f01f9ace282519f29225bc025d30900c27
trials: 2489
workers: 2
pick_up_trials: 1296
delivery_trials: 1193
