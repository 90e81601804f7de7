# SPE 90408 Example Model #6: x/y/z accelerometers and x/y/z gyros gyrocompassing at every
# station, 0-150 deg. Magnitudes and propagation modes: SPE 90408 Appendix D Table D6 (sensor
# terms) and Table D7 (misalignment and depth terms, common to the six example models); weighting
# functions as named per term. Provenance and reference numbers: tests/data/gyro/spe90408/README.md.
ipm_format: 1
model:
  id: SPE90408-EX6
  short_name: SPE 90408 Example Model 6
  long_name: "x/y/z accelerometers + x/y/z stationary gyro, 0-150 deg (SPE 90408 Appendix D)"
  framework: Other
  tool_type: Gyroscopic
  source: "SPE 90408-MS (Torkildsen et al. 2004) Appendix D Tables D6, D7"
parameters:
  inc_min: {value: 0, unit: deg}
  inc_max: {value: 150, unit: deg}
  # The first station's errors act over the whole first interval (the ISCWSA Rev 5 surface rule,
  # docs/ipm-yaml.md §3). Required by Appendix E: on the vertical top holes, where only depth,
  # misalignment and accelerometer terms act, half a first interval leaves Table E2 at 2000 ft
  # 2.7 ft2 low (docs/gyro-model.md §9).
  first_station_full_interval: true
  noise_reduction_factor: 1.0
  gyro: {configuration: xyz, mode: stationary}
terms:
  # x/y/z accelerometers (SPE 90408 Appendix D Table D6 / weighting Table 1); the built-in weights
  # are the same functions (docs/error-model.md §4.4).
  - {code: AXYZ-B, description: "x/y accelerometer bias (Table D6 / Table 1)",
     weighting: AXYZ-XYB, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AZ-B, description: "z accelerometer bias (Table D6 / Table 1)",
     weighting: AXYZ-ZB, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AXYZ-SF, description: "accelerometer scale factor (Table D6 / Table 1)",
     weighting: AXYZ-SF, magnitude: 0.0005, unit: "-", propagation: S}
  - {code: AXYZ-MIS, description: "accelerometer misalignment (Table D6 / Table 1)",
     weighting: AXYZ-MIS, magnitude: 0.05, unit: deg, propagation: S}
  # x/y/z stationary gyro (SPE 90408 Appendix D Table D6 / weighting Table 3); the built-in
  # weights are the same functions (docs/error-model.md §4.3).
  - {code: GB1, description: "x/y gyro bias, high-side axis (Table D6 / Table 3)",
     weighting: GXYZ-XYB1, magnitude: 0.1, unit: deg/hr, propagation: S}
  - {code: GB2, description: "x/y gyro bias, lateral axis (Table D6 / Table 3)",
     weighting: GXYZ-XYB2, magnitude: 0.1, unit: deg/hr, propagation: S}
  - {code: GRN, description: "x/y gyro random noise (Table D6 / Table 3), NRF 1",
     weighting: GXYZ-XYRN, magnitude: 0.1, unit: deg/hr, propagation: R}
  - {code: GD1, description: "x/y g-dependent bias 1 (Table D6 / Table 3)",
     weighting: GXYZ-XYG1, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GD2, description: "x/y g-dependent bias 2 (Table D6 / Table 3)",
     weighting: GXYZ-XYG2, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GD3, description: "x/y g-dependent bias 3 (Table D6 / Table 3)",
     weighting: GXYZ-XYG3, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GD4, description: "x/y g-dependent bias 4 (Table D6 / Table 3)",
     weighting: GXYZ-XYG4, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: ZB, description: "z gyro bias (Table D6 / Table 3)",
     weighting: GXYZ-ZB, magnitude: 0.1, unit: deg/hr, propagation: S}
  - {code: ZRN, description: "z gyro random noise (Table D6 / Table 3), NRF 1",
     weighting: GXYZ-ZRN, magnitude: 0.1, unit: deg/hr, propagation: R}
  - {code: ZD1, description: "z g-dependent bias 1 (Table D6 / Table 3)",
     weighting: GXYZ-ZG1, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: ZD2, description: "z g-dependent bias 2 (Table D6 / Table 3)",
     weighting: GXYZ-ZG2, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GSF, description: "gyro scale factor (Table D6 / Table 3)",
     formula: {azimuth: "Tan(Latitude) * Sin(AzT) * Sin(Inc) * Cos(Inc)"},
     magnitude: 0.001, unit: "-", propagation: S}
  - {code: GMIS, description: "gyro misalignment (Table D6 / Table 3)",
     formula: {azimuth: "1 / Cos(Latitude)"}, magnitude: 0.05, unit: deg, propagation: S}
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
