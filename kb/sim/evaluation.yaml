# manip evaluate (sim_check/evaluation.py, issue 6): the thesis's experiment (chapter 6) run
# in simulation, and the physical experiment's own figures to compare with.
kind: evaluation

protocol:                      # section 4.10.4, with perception noise on (kb/sim/physics.yaml noise)
  max_attempts: 8              # per scene: after a poor strategy the thesis tries R = 2, 3 "and so on";
                               # a simulated run stops after this many attempts (reported as gave_up)
  scenes_per_experiment: 12    # section 5.1.2: each experiment drew 12 scenes at random (--random N)

thesis:                        # chapter 6, Figures 6-5 to 6-8 (82 trials over 8 experiments)
  trials: 82
  experiments: 8
  overall_success: 0.44        # Figure 6-5: attempts that delivered the object
  pick_up_success: 0.54        # Figure 6-7: attempts that picked the object up from its support
  delivery_success: 0.89       # Figure 6-8: of the objects picked up, those delivered
  sensor_failures: 0.91        # Figure 6-6: of the failures, those from sensor (perception) errors ...
  strategy_failures: 0.09      # ... and those from a poor strategy
  counts:                      # the figures as counts out of their totals, reconstructed from the
                               # printed percentages (docs/decisions.md, "The thesis's counts"):
                               # [count, total]; each count is the one whole number that rounds to
                               # the printed percent of its total
    overall_success: [36, 82]      # Figure 6-5: 36/82 = 43.9 %
    sensor_failures: [42, 46]      # Figure 6-6: of the 82 - 36 = 46 failures, 42 = 91.3 % ...
    strategy_failures: [4, 46]     # ... and 4 = 8.7 %
    pick_up_success: [44, 82]      # Figure 6-7: 44/82 = 53.7 %
    delivery_success: [39, 44]     # Figure 6-8: of the 44 picked up, 39 = 88.6 % (not 36: see docs/decisions.md)
