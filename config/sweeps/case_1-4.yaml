# Operability of the case 1-4 lift (175 t manifold at 197 m, JONSWAP) with the soft-PLC running
# iec_programs/ahc_main.st: the issue 15 grid, 6 x 5 x 5 sea states x 3 seeds = 450 cases of
# 600 s (about 4 s each on one core). docs/sweep.md.
#   build/bin/hils sweep config/sweeps/case_1-4.yaml --out results/sweep/case_1-4
base: ../scenarios/case_1-4.yaml
controller: softplc
duration_s: 600
vary:
  sea.hs_m: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
  sea.tp_s: [6, 8, 10, 12, 14]
  sea.heading_deg: [0, 45, 90, 135, 180]
  seed: [1, 2, 3]
criteria:
  depth_error_peak_m: 0.10
  rope_slack: false
  tension_max_kN: 3000
