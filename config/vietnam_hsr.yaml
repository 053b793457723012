# Vietnam North-South high-speed line with the ERRI high-speed vehicle: the wheel
# wear study of paper 003 (350 km/h on the R 5000 m curve, 100 mm cant deficiency,
# Archard law k 1e-3, H 2943 MPa, mu 0.4).  003 reports a maximum wheel wear of
# 0.2-0.4 mm and a critical speed that rises 3-5 % early, then falls 10-15 %.
# The step depths and the number of steps are the choice of this case file (003
# does not state its update interval in millimetres).
#
# Run:   ./railwear config/vietnam_hsr.yaml          (outputs in out/vietnam_hsr/)
# Check: ./railwear --check config/vietnam_hsr.yaml
name: vietnam_hsr
description: ERRI high-speed vehicle on the Vietnam HSR R 5000 m curve at 350 km/h, Archard wear (003)

vehicle: ../data/vehicles/erri_hsr.yaml
line: ../data/lines/vietnam_r5000.yaml     # mu 0.4 on tread and flange
track: ../data/tracks/rigid.yaml

wheel:
  profile: ../data/profiles/s1002.txt     # S1002, diameter 920 mm
  material:
    # ER8 wheel steel (data/materials/ER8.yaml) with the Archard law of 003
    name: ER8_archard
    kind: wheel
    source: "EN 13262 ER8; wear law of 003 (Archard k 1e-3, H 2943 MPa)"
    hardness: 300        # HB, 003: H 2943 MPa ~ 300 HB
    youngs_modulus: 210
    poisson: 0.283
    yield_strength: 540
    shear_yield: 312
    rcf: {alpha: 8.9e5, beta: -1.02, crack_ratio: 9}
    wear:
      law: archard
      archard: {k: 1e-3, hardness: 2943}
rail:
  profile: ../data/profiles/60e1.txt      # UIC60 (60E1), inclination 1:40 from the line
  material:
    name: UIC60_900A_archard
    kind: rail
    source: "UIC 860 grade 900A; wear law of 003 (Archard k 1e-3, H 2943 MPa)"
    hardness: 300
    youngs_modulus: 210
    poisson: 0.283
    yield_strength: 510
    shear_yield: 294
    rcf: {alpha: 8.9e5, beta: -1.02, crack_ratio: 9}
    wear:
      law: archard
      archard: {k: 1e-3, hardness: 2943}

campaign:
  wheel_steps: 8
  wheel_step_depth: 0.1   # mm per step; the deepest cumulative wear reaches 003's 0.2-0.4 mm
  rail_steps: 1
  rail_step_depth: 0.1
  update_rail: false      # 003 follows the wheel profile only
  sample_distance: 0.5    # m
  report_wheel: leading_right   # outer wheel of the left-hand curve: the most worn

dynamics:
  creep_law: she

indices:
  nonlinear: true         # perturbation method (003 §4, 001 §5.1) on every step's profiles
  v_max: 720              # km/h
