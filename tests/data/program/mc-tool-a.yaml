# Test tool for the survey-program Monte Carlo (tests/unit/program_test.cpp): one term per
# propagation mode with weights the test can apply to the measurements itself.
ipm_format: 1
model: {id: MC-TOOL-A, short_name: MC tool A, framework: ISCWSA Rev4}
terms:
  - {code: T-R, formula: {depth: "1"},  magnitude: 0.5,  unit: m,   propagation: R}
  - {code: T-S, formula: {inclination: "1"}, magnitude: 0.2, unit: deg, propagation: S}
  - {code: T-W, formula: {azimuth: "1"}, magnitude: 0.3, unit: deg, propagation: W}
  - {code: T-G, formula: {depth: "MD"}, magnitude: 0.002, unit: "-", propagation: G}
