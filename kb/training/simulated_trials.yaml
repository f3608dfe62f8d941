# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.
# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.
kind: simulated_trials
command: manip train --sim --ship --seed 0
seed: 0
physics: kb/sim/physics.yaml
physics_sha256: 892194d18890a3bbc1f33b9f656e4224fdea2073f87bc795e1e545757a110d75
trials: 2494
workers: 2
pick_up_trials: 1296
delivery_trials: 1198
