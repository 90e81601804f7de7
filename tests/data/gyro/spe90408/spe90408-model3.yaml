# SPE 90408 Example Model #3: x/y/z accelerometers; x/y gyros gyrocompassing up to 17 deg and
# running continuously from 17 to 150 deg, initialised by the gyrocompass at 17 deg. Magnitudes,
# propagation modes and tool parameters: SPE 90408 Appendix D Table D3 (sensor terms, inclination
# ranges, noise reduction factor, running speed) and Table D7 (misalignment and depth terms);
# weighting functions as named per term. Hybrid semantics: docs/error-model.md §4.6.
# Provenance and reference numbers: tests/data/gyro/spe90408/README.md.
ipm_format: 1
model:
  id: SPE90408-EX3
  short_name: SPE 90408 Example Model 3
  long_name: "x/y/z accelerometers + x/y gyro, stationary 0-17 deg, continuous 17-150 deg (SPE 90408 Appendix D)"
  framework: Other
  tool_type: Gyroscopic
  source: "SPE 90408-MS (Torkildsen et al. 2004) Appendix D Tables D3, D7"
parameters:
  inc_min: {value: 0, unit: deg}
  inc_max: {value: 150, unit: deg}
  # The first station's errors act over the whole first interval (the ISCWSA Rev 5 surface rule,
  # docs/ipm-yaml.md §3). Required by Appendix E: on the vertical top holes, where only depth,
  # misalignment and accelerometer terms act, half a first interval leaves Table E2 at 2000 ft
  # 2.7 ft2 low (docs/gyro-model.md §9).
  first_station_full_interval: true
  noise_reduction_factor: 0.5
  gyro: {configuration: xy, mode: hybrid, static_end_inc: {value: 17, unit: deg},
         init_inc: {value: 17, unit: deg}, continuous_end_inc: {value: 150, unit: deg},
         running_speed: {value: 2160, unit: m/hr}, initialisation: stationary}
terms:
  # x/y/z accelerometers (SPE 90408 Appendix D Table D3 / weighting Table 1); the built-in weights
  # are the same functions (docs/error-model.md §4.4).
  - {code: AXYZ-B, description: "x/y accelerometer bias (Table D3 / Table 1)",
     weighting: AXYZ-XYB, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AZ-B, description: "z accelerometer bias (Table D3 / Table 1)",
     weighting: AXYZ-ZB, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AXYZ-SF, description: "accelerometer scale factor (Table D3 / Table 1)",
     weighting: AXYZ-SF, magnitude: 0.0005, unit: "-", propagation: S}
  - {code: AXYZ-MIS, description: "accelerometer misalignment (Table D3 / Table 1)",
     weighting: AXYZ-MIS, magnitude: 0.05, unit: deg, propagation: S}
  # x/y stationary gyro, 0-17 deg (SPE 90408 Appendix D Table D3 / weighting Table 4). Above 17 deg
  # each systematic term keeps the value it had at the initialisation (docs/error-model.md §4.6
  # step 3).
  - {code: GB1, description: "x/y gyro bias, high-side axis (Table D3 / Table 4)",
     weighting: GXY-B1, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GB2, description: "x/y gyro bias, lateral axis (Table D3 / Table 4)",
     weighting: GXY-B2, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GD1, description: "g-dependent bias, lateral axis, high-side g (Table D3 / Table 4)",
     weighting: GXY-G1, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GD2, description: "g-dependent bias, lateral axis, axial g (Table D3 / Table 4)",
     formula: {azimuth: "Cos(AzT) * Cos(Inc) / (EarthRate * Cos(Latitude))"},
     magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GD3, description: "g-dependent bias, high-side axis, axial g (Table D3 / Table 4)",
     formula: {azimuth: "Sin(AzT) / (EarthRate * Cos(Latitude))"},
     magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GD4, description: "g-dependent bias, high-side axis, high-side g (Table D3 / Table 4)",
     weighting: GXY-G4, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GSF, description: "gyro scale factor (Table D3 / Table 4)",
     formula: {azimuth: "Tan(Latitude) * Sin(AzT) * Tan(Inc)"},
     magnitude: 0.001, unit: "-", propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  - {code: GMIS, description: "gyro misalignment (Table D3 / Table 4)",
     formula: {azimuth: "1 / (Cos(Latitude) * Cos(Inc))"},
     magnitude: 0.05, unit: deg, propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
  # Gyro noise: random on the stationary stations (no noise reduction), and the noise of the
  # initialising gyrocompass reading, reduced by the noise reduction factor 0.5 of Table D3 (in
  # the GXY-RN weight), carried as one systematic error per continuous section
  # (docs/error-model.md §4.6 step 3).
  - {code: GRN, description: "x/y gyro random noise on stationary stations (Table D3 / Table 4)",
     formula: {azimuth: "Sqrt(1 - Cos(AzT)^2 * Sin(Inc)^2) / (EarthRate * Cos(Latitude) * Cos(Inc))"},
     magnitude: 0.1, unit: deg/hr, propagation: R, active_inc: {max: {value: 17, unit: deg}}}
  - {code: GRN-INIT, description: "noise of the initialising gyrocompass, NRF 0.5 (Table D3 / Table 4)",
     weighting: GXY-RN, magnitude: 0.1, unit: deg/hr, propagation: S,
     active_inc: {min: {value: 17, unit: deg}}, carry: init_only}
  # x/y continuous gyro, 17-150 deg (SPE 90408 Appendix D Table D3 / weighting Table 7).
  - {code: GXY-GD, description: "x/y gyro drift (Table D3 / Table 7)",
     recurrence: {type: drift, factor: xy}, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: GXY-GRW, description: "x/y gyro random walk (Table D3 / Table 7)",
     recurrence: {type: random_walk, factor: xy}, magnitude: 0.5, unit: deg/sqrt(hr), propagation: S}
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
