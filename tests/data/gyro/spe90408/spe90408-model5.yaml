# SPE 90408 Example Model #5: x/y/z accelerometers; x/y/z gyros initialised by a gyrocompass at the
# first station and running continuously from there, 0-150 deg. Magnitudes, propagation modes and
# tool parameters: SPE 90408 Appendix D Table D5 (sensor terms, running speed) and Table D7
# (misalignment and depth terms); weighting functions as named per term. The initialisation errors
# are the x/y/z stationary terms frozen at the first station (docs/error-model.md §4.6 step 3).
# Provenance and reference numbers: tests/data/gyro/spe90408/README.md.
ipm_format: 1
model:
  id: SPE90408-EX5
  short_name: SPE 90408 Example Model 5
  long_name: "x/y/z accelerometers + x/y/z gyro, initialised at the first station, continuous 0-150 deg (SPE 90408 Appendix D)"
  framework: Other
  tool_type: Gyroscopic
  source: "SPE 90408-MS (Torkildsen et al. 2004) Appendix D Tables D5, D7"
parameters:
  inc_min: {value: 0, unit: deg}
  inc_max: {value: 150, unit: deg}
  # The first station's errors act over the whole first interval (the ISCWSA Rev 5 surface rule,
  # docs/ipm-yaml.md §3). Required by Appendix E: on the vertical top holes, where only depth,
  # misalignment and accelerometer terms act, half a first interval leaves Table E2 at 2000 ft
  # 2.7 ft2 low (docs/gyro-model.md §9).
  first_station_full_interval: true
  noise_reduction_factor: 1.0
  gyro: {configuration: xyz, mode: continuous, running_speed: {value: 2160, unit: m/hr},
         initialisation: stationary}
terms:
  # x/y/z accelerometers (SPE 90408 Appendix D Table D5 / weighting Table 1); the built-in weights
  # are the same functions (docs/error-model.md §4.4).
  - {code: AXYZ-B, description: "x/y accelerometer bias (Table D5 / Table 1)",
     weighting: AXYZ-XYB, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AZ-B, description: "z accelerometer bias (Table D5 / Table 1)",
     weighting: AXYZ-ZB, magnitude: 0.005, unit: m/s2, propagation: S}
  - {code: AXYZ-SF, description: "accelerometer scale factor (Table D5 / Table 1)",
     weighting: AXYZ-SF, magnitude: 0.0005, unit: "-", propagation: S}
  - {code: AXYZ-MIS, description: "accelerometer misalignment (Table D5 / Table 1)",
     weighting: AXYZ-MIS, magnitude: 0.05, unit: deg, propagation: S}
  # Initialisation: the x/y/z gyrocompass terms (SPE 90408 Appendix D Table D5 / weighting Table 3)
  # at the first station, carried unchanged (the noise terms become one systematic error).
  - {code: GB1-I, description: "x/y gyro bias, high-side axis (Table D5 / Table 3), initialisation",
     weighting: GXYZ-XYB1, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GB2-I, description: "x/y gyro bias, lateral axis (Table D5 / Table 3), initialisation",
     weighting: GXYZ-XYB2, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GRN-I, description: "x/y gyro random noise (Table D5 / Table 3), initialisation, NRF 1",
     weighting: GXYZ-XYRN, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GD1-I, description: "x/y g-dependent bias 1 (Table D5 / Table 3), initialisation",
     weighting: GXYZ-XYG1, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GD2-I, description: "x/y g-dependent bias 2 (Table D5 / Table 3), initialisation",
     weighting: GXYZ-XYG2, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GD3-I, description: "x/y g-dependent bias 3 (Table D5 / Table 3), initialisation",
     weighting: GXYZ-XYG3, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GD4-I, description: "x/y g-dependent bias 4 (Table D5 / Table 3), initialisation",
     weighting: GXYZ-XYG4, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: ZB-I, description: "z gyro bias (Table D5 / Table 3), initialisation",
     weighting: GXYZ-ZB, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: ZRN-I, description: "z gyro random noise (Table D5 / Table 3), initialisation, NRF 1",
     weighting: GXYZ-ZRN, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: ZD1-I, description: "z g-dependent bias 1 (Table D5 / Table 3), initialisation",
     weighting: GXYZ-ZG1, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: ZD2-I, description: "z g-dependent bias 2 (Table D5 / Table 3), initialisation",
     weighting: GXYZ-ZG2, magnitude: 0.5, unit: deg/hr, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GSF-I, description: "gyro scale factor (Table D5 / Table 3), initialisation",
     formula: {azimuth: "Tan(Latitude) * Sin(AzT) * Sin(Inc) * Cos(Inc)"},
     magnitude: 0.001, unit: "-", propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  - {code: GMIS-I, description: "gyro misalignment (Table D5 / Table 3), initialisation",
     formula: {azimuth: "1 / Cos(Latitude)"}, magnitude: 0.05, unit: deg, propagation: S, active_inc: {min: {value: 0, unit: deg}}, carry: init_only}
  # x/y/z continuous gyro from the first station (SPE 90408 Appendix D Table D5 / weighting Table 6).
  - {code: XYZ-GD, description: "x/y/z gyro drift (Table D5 / Table 6)",
     recurrence: {type: drift, factor: xyz}, magnitude: 0.5, unit: deg/hr, propagation: S}
  - {code: XYZ-GRW, description: "x/y/z gyro random walk (Table D5 / Table 6)",
     recurrence: {type: random_walk, factor: xyz}, magnitude: 0.5, unit: deg/sqrt(hr), propagation: S}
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
