# The study's protocol, fixed before its runs (issue 24): which data tunes, which judges, and the
# smallest effect of interest (SESOI) of each metric. scripts/claims_report.py applies it to every
# claim alike: a paired difference whose 95 % interval lies inside +-SESOI is "equal", one whose
# interval crosses +-SESOI is "inconclusive", one entirely beyond it is a difference.
test_set:             # what judges: every claim in the README comes from these runs
  slopes_deg: [18, 22, 26, 28]
  headings_deg: [0, 45, 90]
  seeds: {first: 1, count: 20}
tuning_set:           # what tunes (gains, rule bases): never judged on
  slopes_deg: [20, 24]
  headings_deg: [0]
  seeds: {first: 101, count: 20}
sesoi:
  true_min_margin_mm: 5.0     # 10 % of the robot's flat-ground margin (about 50 mm)
  speed_fraction: 0.10        # of the comparator's mean speed (distance per minute)
  climb_rate: 0.10            # of the share of worlds climbed at one slope
  climb_slope_deg: 1.0        # of the slope at which half (or 90 %) of the worlds are climbed
bootstrap: {resamples: 4000, seed: 1}   # paired, over worlds (seeds)
