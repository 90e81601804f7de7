# SPE 90408 Example Model #1: x/y accelerometers and x/y gyros gyrocompassing at every station,
# 0-150 deg. Magnitudes and propagation modes: SPE 90408 Appendix D Table D1 (sensor terms) and
# Table D7 (misalignment and depth terms, common to the six example models); weighting functions
# as named per term. Provenance and reference numbers: tests/data/gyro/spe90408/README.md.
ipm_format: 1
model:
  id: SPE90408-EX1
  short_name: SPE 90408 Example Model 1
  long_name: "x/y accelerometers + x/y stationary gyro, 0-150 deg (SPE 90408 Appendix D)"
  framework: Other
  tool_type: Gyroscopic
  source: "SPE 90408-MS (Torkildsen et al. 2004) Appendix D Tables D1, D7"
parameters:
  inc_min: {value: 0, unit: deg}
  inc_max: {value: 150, unit: deg}
  # The first station's errors act over the whole first interval (the ISCWSA Rev 5 surface rule,
  # docs/ipm-yaml.md §3). Required by Appendix E: on the vertical top holes, where only depth,
  # misalignment and accelerometer terms act, half a first interval leaves Table E2 at 2000 ft
  # 2.7 ft2 low (docs/gyro-model.md §9).
  first_station_full_interval: true
  noise_reduction_factor: 1.0
  gyro: {configuration: xy, mode: stationary}
terms:
  # x/y accelerometers (SPE 90408 Appendix D Table D1 / weighting Table 2): inclination from the
  # two cross-axial accelerometers, I = asin(g_xy/G), so a bias moves I by 1/(G cos I).
  - {code: AXY-B, description: "x/y accelerometer bias (Table D1 / Table 2)",
     formula: {inclination: "1 / (Gfield * Cos(Inc))"}, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AXY-SF, description: "x/y accelerometer scale factor (Table D1 / Table 2)",
     formula: {inclination: "Tan(Inc)"}, magnitude: 0.0005, unit: "-", propagation: S}
  - {code: AXY-MIS, description: "x/y accelerometer misalignment (Table D1 / Table 2)",
     formula: {inclination: "1"}, magnitude: 0.05, unit: deg, propagation: S}
  - {code: AXY-GB, description: "gravity field error (Table D1 / Table 2)",
     formula: {inclination: "Tan(Inc) / Gfield"}, magnitude: 0.005, unit: m/s2, propagation: S}
  # x/y stationary gyro (SPE 90408 Appendix D Table D1 / weighting Table 4); the built-in weights
  # are the same functions (docs/error-model.md §4.2).
  - {code: GB1, description: "x/y gyro bias, high-side axis (Table D1 / Table 4)",
     weighting: GXY-B1, magnitude: 0.1, unit: deg/hr, propagation: S}
  - {code: GB2, description: "x/y gyro bias, lateral axis (Table D1 / Table 4)",
     weighting: GXY-B2, magnitude: 0.1, unit: deg/hr, propagation: S}
  - {code: GRN, description: "x/y gyro random noise (Table D1 / Table 4), NRF 1",
     weighting: GXY-RN, magnitude: 0.1, unit: deg/hr, propagation: R}
  - {code: GD1, description: "g-dependent bias, lateral axis, high-side g (Table D1 / Table 4)",
     weighting: GXY-G1, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GD2, description: "g-dependent bias, lateral axis, axial g (Table D1 / Table 4)",
     formula: {azimuth: "Cos(AzT) * Cos(Inc) / (EarthRate * Cos(Latitude))"},
     magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GD3, description: "g-dependent bias, high-side axis, axial g (Table D1 / Table 4)",
     formula: {azimuth: "Sin(AzT) / (EarthRate * Cos(Latitude))"},
     magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GD4, description: "g-dependent bias, high-side axis, high-side g (Table D1 / Table 4)",
     weighting: GXY-G4, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GSF, description: "gyro scale factor (Table D1 / Table 4)",
     formula: {azimuth: "Tan(Latitude) * Sin(AzT) * Tan(Inc)"},
     magnitude: 0.001, unit: "-", propagation: S}
  - {code: GMIS, description: "gyro misalignment (Table D1 / Table 4)",
     formula: {azimuth: "1 / (Cos(Latitude) * Cos(Inc))"},
     magnitude: 0.05, unit: deg, propagation: S}
  # Tool misalignment, "alternative 3" (SPE 90408 Appendix D Table D7 / weighting Table 9): the
  # ISCWSA Rev 4 XYM1-XYM4 and SAG functions (docs/error-model.md §3.3).
  - {code: MIS1, description: "misalignment 1 (Table D7 / Table 9)", weighting: XYM1,
     magnitude: 0.1, unit: deg, propagation: S}
  - {code: MIS2, description: "misalignment 2 (Table D7 / Table 9)", weighting: XYM2,
     magnitude: 0.1, unit: deg, propagation: S}
  - {code: MIS3, description: "misalignment 3 (Table D7 / Table 9)", weighting: XYM3,
     magnitude: 0.2, unit: deg, propagation: S}
  - {code: MIS4, description: "misalignment 4 (Table D7 / Table 9)", weighting: XYM4,
     magnitude: 0.2, unit: deg, propagation: S}
  - {code: VSAG, description: "BHA sag (Table D7 / Table 9)", weighting: SAG,
     magnitude: 0.1, unit: deg, propagation: S}
  # Depth (SPE 90408 Appendix D Table D7 / weighting Table 10): reference random and systematic,
  # scale factor correlated per well, stretch correlated globally.
  - {code: DRE, description: "depth reference, random (Table D7 / Table 10)", weighting: DREF,
     magnitude: 0.5, unit: m, propagation: R}
  - {code: DSR, description: "depth reference, systematic (Table D7 / Table 10)", weighting: DREF,
     magnitude: 0.5, unit: m, propagation: S}
  - {code: DSC, description: "depth scale (Table D7 / Table 10)", weighting: DSF,
     magnitude: 0.001, unit: "-", propagation: W}
  - {code: DST, description: "depth stretch (Table D7 / Table 10)", weighting: DST,
     magnitude: 5.0e-7, unit: 1/m, propagation: G}
