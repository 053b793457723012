# CRH2 EMU on the Wuhan - Guangzhou high-speed line (paper 002, Shi et al.): wheel wear with
# the curve statistics of 002 Table 2 laid out as one 50 km line (data/lines/
# wuhan_guangzhou.yaml), LMA wheel on CN60 rail 1:40 (documented substitutes of
# data/profiles/), USFD law, adaptive steps of D_step = 0.025 mm (002 §3.1 uses 0.1 mm,
# which is not converged here: docs/validation.md, "CRH2, step size").  Measured
# (002 §3.1): maximum wear about 0.35 mm at 83 000 km and about 0.7 mm at 192 000 km
# (data/measured/crh2_wear_depth.csv).  Rigid track here: 002's CRTS I slab
# (data/tracks/crts1_slab.yaml) enters the dynamics only through the vertical load ratio
# (docs/dynamics.md), which on these smooth rails is 1: with it the first step of 0.1 mm
# takes 14 685.8 km against 14 686.3 km on rigid track, and the first 2 km of the line
# cost 13.7 s against 1.4 s.
name: crh2_wuhan_guangzhou
description: CRH2 on the Wuhan - Guangzhou line, 002 Table 2 curve shares, LMA/CN60, D_step 0.025 mm

vehicle: ../data/vehicles/crh2.yaml
line: ../data/lines/wuhan_guangzhou.yaml
track: ../data/tracks/rigid.yaml

wheel:
  generate: lma
  radius: 430             # mm (CASES.md: wheel diameter 860 mm)
  material: ../data/materials/R8T.yaml
rail:
  generate: cn60
  material: ../data/materials/UIC60_900A.yaml

damage:
  nx: 20
  ny: 20

update:
  sigma: 1.0

campaign:
  wheel_steps: 80         # the deepest cumulative wear grows by less than D_step per step (the
                          # worn spot moves): 80 steps to pass 002's 0.35 mm
  wheel_step_depth: 0.025 # mm: 002 §3.1 takes 0.1 mm; halving it twice moves the mileage
                          # to 0.35 mm by +88 % and +13 %, so the case runs converged to ~4 %
  rail_steps: 1
  update_rail: false      # 002 studies the wheel
  sample_distance: 2.0    # m: 350 km/h over 50 km
  report_wheel: leading_left
  step_scaling: wheel_mean  # 002 eq. 26: the wear averaged over the wheelsets sets the step

dynamics:
  creep_law: she

indices:
  nonlinear: false
