# Random errors only (depth and inclination), for the parent/sidetrack Monte Carlo where the
# shared random sources must dominate (tests/unit/program_test.cpp).
ipm_format: 1
model: {id: MC-TOOL-R, short_name: MC tool R, framework: ISCWSA Rev4}
terms:
  - {code: T-R, formula: {depth: "1"}, magnitude: 0.5, unit: m, propagation: R}
  - {code: T-RI, formula: {inclination: "1"}, magnitude: 0.2, unit: deg, propagation: R}
