# The study's protocol, fixed before its runs (issue 24): which data tunes, which judges, the task
# a run must do, and the smallest effect of interest (SESOI) of each metric. scripts/claims_report.py
# applies it to every claim alike: a paired difference whose 95 % interval lies inside +-SESOI is
# "equal", one whose interval crosses +-SESOI is "inconclusive", one entirely beyond it is a difference.
# Amended once, before the runs now committed: the 16 s walk and its cycles rule became the fixed
# task below, the tuning grid moved (tune_controllers.py), and the paper's large linear gains left the
# test set (the tuned linear PD is the fair comparator); the first runs are in git history.
test_set:             # what judges: every claim in the README comes from these runs
  slopes_deg: [18, 22, 26, 28]
  headings_deg: [0, 45, 90]
  seeds: {first: 1, count: 20}
  controllers: [none, guard, linear-small, fuzzy, linear-tuned, fuzzy-tuned]
tuning_set:           # what tunes (gains, rule bases): never judged on
  slopes_deg: [20, 24]
  headings_deg: [0]
  seeds: {first: 101, count: 20}
task:                 # climbed means: walked this far along the heading within the limit, never
  distance_m: 0.5     # overturned or held. 0.5 m is 7-8 tripod cycles, 2.5 body lengths; 1 m would
  time_limit_s: 30    # double each run and the whole study would not fit 20 min on 2 cores
sesoi:
  true_min_margin_mm: 5.0     # 10 % of the robot's flat-ground margin (about 50 mm)
  task_time_fraction: 0.10    # of the comparator's mean time to finish
  outside_s_per_m: 1.0        # a second more of the COM outside the feet per metre walked
  climb_rate: 0.10            # of the share of worlds climbed at one slope
  climb_slope_deg: 1.0        # of the slope at which half (or 90 %) of the worlds are climbed
bootstrap: {resamples: 4000, seed: 1}   # paired, over worlds (seeds)
