# SPE 90408 Example Model #2: x/y accelerometers; a z (axial) gyro running continuously from the
# first station, initialised from an external azimuth reference. Magnitudes, propagation modes and
# tool parameters: SPE 90408 Appendix D Table D2 (sensor terms, running speed) and Table D7
# (misalignment and depth terms); weighting functions as named per term. The z gyro sees a rotation
# about the vertical through cos I, so the model is undefined at 90 deg (the paper gives no values
# there). Provenance and reference numbers: tests/data/gyro/spe90408/README.md.
ipm_format: 1
model:
  id: SPE90408-EX2
  short_name: SPE 90408 Example Model 2
  long_name: "x/y accelerometers + external azimuth reference + z continuous gyro (SPE 90408 Appendix D)"
  framework: Other
  tool_type: Gyroscopic
  source: "SPE 90408-MS (Torkildsen et al. 2004) Appendix D Tables D2, D7"
parameters:
  inc_min: {value: 0, unit: deg}
  inc_max: {value: 150, unit: deg}
  # The first station's errors act over the whole first interval (the ISCWSA Rev 5 surface rule,
  # docs/ipm-yaml.md §3). Required by Appendix E: on the vertical top holes, where only depth,
  # misalignment and accelerometer terms act, half a first interval leaves Table E2 at 2000 ft
  # 2.7 ft2 low (docs/gyro-model.md §9).
  first_station_full_interval: true
  gyro: {configuration: z, mode: continuous, running_speed: {value: 2160, unit: m/hr},
         initialisation: external}
terms:
  # x/y accelerometers (SPE 90408 Appendix D Table D2 / weighting Table 2): inclination from the
  # two cross-axial accelerometers, I = asin(g_xy/G), so a bias moves I by 1/(G cos I).
  - {code: AXY-B, description: "x/y accelerometer bias (Table D2 / Table 2)",
     formula: {inclination: "1 / (Gfield * Cos(Inc))"}, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AXY-SF, description: "x/y accelerometer scale factor (Table D2 / Table 2)",
     formula: {inclination: "Tan(Inc)"}, magnitude: 0.0005, unit: "-", propagation: S}
  - {code: AXY-MIS, description: "x/y accelerometer misalignment (Table D2 / Table 2)",
     formula: {inclination: "1"}, magnitude: 0.05, unit: deg, propagation: S}
  - {code: AXY-GB, description: "gravity field error (Table D2 / Table 2)",
     formula: {inclination: "Tan(Inc) / Gfield"}, magnitude: 0.005, unit: m/s2, propagation: S}
  # External azimuth reference (SPE 90408 Appendix D Table D2 / weighting Table 5): one systematic
  # azimuth error from the first station on (docs/error-model.md §4.6 step 5).
  - {code: EXTREF, description: "external reference azimuth (Table D2 / Table 5)", weighting: AZ,
     magnitude: 5.0, unit: deg, propagation: S}
  # z continuous gyro from the first station (SPE 90408 Appendix D Table D2 / weighting Table 8).
  - {code: Z-GD, description: "z gyro drift (Table D2 / Table 8)",
     recurrence: {type: drift, factor: z}, magnitude: 1.0, unit: deg/hr, propagation: S}
  - {code: Z-GRW, description: "z gyro random walk (Table D2 / Table 8)",
     recurrence: {type: random_walk, factor: z}, magnitude: 1.0, unit: deg/sqrt(hr), propagation: S}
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
