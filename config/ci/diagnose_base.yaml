# CI-sized case for the discrepancy workflow (railwear diagnose / synth, docs/diagnose.md):
# the Sirio tram on the first 300 m of Florence line T1 (a straight with two crossovers
# and the depot switch, then the 150 m radius curve), one rail step, two wheel steps,
# a coarse FASTSIM grid.  The base model of the tests: dry rails (mu 0.4), the USFD
# wear law, no flange-tip running over the crossings, no rail wear evolution.
name: diagnose_base
description: Sirio tram, first 300 m of Florence T1, CI-sized (diagnose tests)

vehicle: ../../data/vehicles/sirio_tram.yaml
line: diagnose_line.yaml
track: ../../data/tracks/rigid.yaml

wheel:
  profile: ../../data/profiles/sirio_tram_wheel.txt
  material: ../../data/materials/R8T.yaml
rail:
  profile: ../../data/profiles/60r2.txt
  material: ../../data/materials/UIC60_900A.yaml

damage:
  nx: 10
  ny: 10
  pressure_cut: none      # the elastic pressure: with the cut at the hardness (the default)
                          # traction_braking hidden at 2.2 changes this case's quantities by
                          # 2.4 um RMS (4.9 um elastic), below the 5 um noise, so none is
                          # named; and the pair hardness_ratio 1.3 + flange_lubrication 0.2,
                          # both fitted within 0.3 %, gets tread_brake_heating as a third
                          # effect at its configuration value (AICc drop 38.6), because the
                          # joint fit of the two stops at a gap of 1.2x the noise: the
                          # response is not smooth enough (docs/diagnose.md)

update:
  sigma: 1.0

campaign:
  wheel_steps: 2
  wheel_step_depth: 0.4
  rail_steps: 1
  rail_step_depth: 0.8
  update_rail: false
  sample_distance: 0.5
  report_wheel: leading_right

dynamics:
  creep_law: she
  contact_lead: false     # with the contact lead the deepest-wear response of this short case to
                          # the friction level is not smooth enough for the fit: friction_level
                          # hidden at 0.28 is fitted 0.253 and leaves a gap of 0.018 mm against
                          # 0.005 mm noise (the other five effects are fitted); diagnose needs
                          # smooth quantities first (docs/diagnose.md)
  run_length: 240
  y_range: 16
  y_step: 0.2

output:
  plots: false
  profiles_csv: false
