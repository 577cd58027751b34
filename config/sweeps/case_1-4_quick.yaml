# A quick look at the case 1-4 lift with the reference AHC law (offline, no network): 4 x 4 x 3
# sea states x 2 seeds = 96 cases of 80 s, the evaluation from 30 s; about 2 min at -j2.
# docs/img/operability.png is its report. docs/sweep.md.
#   build/bin/hils sweep config/sweeps/case_1-4_quick.yaml --out results/sweep/quick
base: ../scenarios/case_1-4.yaml
controller: reference
duration_s: 80
set:
  evaluation.start_s: 30
vary:
  sea.hs_m: [1.0, 2.0, 3.0, 4.0]
  sea.tp_s: [6, 8, 10, 12]
  sea.heading_deg: [0, 45, 90]
  seed: [1, 2]
criteria:
  depth_error_peak_m: 0.10
  rope_slack: false
  tension_max_kN: 3000
