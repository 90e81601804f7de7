# Second tool of the survey-program Monte Carlo: other magnitudes, and no T-G term (a leg whose
# model lacks a W/G term contributes nothing to it).
ipm_format: 1
model: {id: MC-TOOL-B, short_name: MC tool B, framework: ISCWSA Rev4}
terms:
  - {code: T-R, formula: {depth: "1"},  magnitude: 0.2,  unit: m,   propagation: R}
  - {code: T-S, formula: {inclination: "1"}, magnitude: 0.5, unit: deg, propagation: S}
  - {code: T-W, formula: {azimuth: "1"}, magnitude: 0.1, unit: deg, propagation: W}
