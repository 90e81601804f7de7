# Golden CLI cases: args (run from the repository root), optional stdin, expected exit code,
# substrings that stderr/stdout must contain, and optionally an exact golden stdout file.
# Every bad-input rule of docs/cli.md (survey section) and docs/ipm-yaml.md §11 has a case here:
# exit code 2 and a file:line message.
cases:
  - name: version
    args: [--version]
    exit: 0
    stdout_contains: ["eou 0.1.0"]
  - name: help-run
    args: [run, --help]
    exit: 0
    stdout_contains: ["--model", "--survey", "--per-term", "--sigma", "--output-unit", "--declination"]
  - name: readme-example
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, surveys/iscwsa-1.csv, --format, md]
    exit: 0
    golden_stdout: tests/cli/golden/readme-example.md
  - name: run-validity-flags-column
    args: [run, --model, models/owsg-gyro-ns.yaml, --survey, "-", --latitude, "60", --gravity, "9.80665"]
    stdin: "md,inc,azi\n0,0,0\n30,30,45\n60,60,45\n90,90,45\n"
    exit: 0
    stdout_contains: ["# flags: validity rules a station breaks", ",axis_3_inc,flags\n", "\n60,60,45,", ",inc-range+xy-gyrocompass\n"]
    stderr_contains: ["outside the model's valid inclination range [0, 89] deg"]
  - name: run-strict-refuses-invalid-station
    args: [run, --model, models/owsg-gyro-ns.yaml, --survey, "-", --latitude, "60", --gravity, "9.80665", --strict]
    stdin: "md,inc,azi\n0,0,0\n30,30,45\n60,60,45\n90,90,45\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["<stdin>:5: station at MD 90 m, inclination 90 deg, is outside the validity of model GYRO-NS", "inc-range: the model is valid for inclinations 0 to 89 deg", "rules broken: inc-range+xy-gyrocompass"]
  - name: run-strict-accepts-valid-survey
    args: [run, --model, models/owsg-gyro-ns-ct.yaml, --survey, surveys/iscwsa-1.csv, --strict]
    exit: 0
    stdout_contains: [",axis_3_inc,flags\n"]
  - name: per-term-stdin-ft
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --per-term, --depth-unit, ft, --btotal, "48000", --dip, "58", --declination, "2"]
    stdin: |
      md,inc,azi
      0,0,0
      100,0,0
      200,1,45
    exit: 0
    stdout_contains: ["md,term,cov_nn,cov_ee,cov_vv,cov_ne,cov_nv,cov_ev", "# units: md in m", "\n60.96,TOTAL,", "\n60.96,XYM4,"]
  - name: missing-parameter
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stderr_contains: ["eou: error:", "models/iscwsa-mwd-rev5.yaml:", "3 well parameters are missing", "the total magnetic field (needed by term ABXY-TI1S): give --btotal NT, '# btotal_nT: ...' in the survey, or 'btotal_nT' under parameters in the model", "the magnetic dip (needed by term ABXY-TI1S): give --dip DEG, '# dip_deg: ...'", "the declination (needed by term ABXY-TI1S): give --declination DEG, '# declination_deg: ...'", "--magnetic-model wmm2025"]
  - name: run-follow-options-need-their-switch
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, surveys/iscwsa-1.csv, --idle-timeout, "5"]
    exit: 2
    stderr_contains: ["--idle-timeout requires --follow"]
    stdout_empty: true
  - name: run-alert-exec-needs-tolerance
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, surveys/iscwsa-1.csv, --alert-exec, "true"]
    exit: 2
    stderr_contains: ["--alert-exec requires --tolerance"]
    stdout_empty: true
  - name: run-offset-without-slot-names-the-offset
    args: [run, --model, tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml, --survey, tests/data/clearance/surveys/reference-well.csv, --offset, surveys/iscwsa-1.csv]
    exit: 2
    stderr_contains: ["eou: error: surveys/iscwsa-1.csv", "no slot: expected metadata '# slot_north_m: N'"]
    stdout_empty: true
  - name: run-offset-reference-without-slot-names-the-survey
    args: [run, --follow, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --offset, tests/data/clearance/surveys/01-well.csv]
    stdin: "# latitude_deg: 60\n# gravity_mps2: 9.80665\n# btotal_nT: 50000\n# dip_deg: 72\n# declination_deg: -4\nmd,inc,azi\n0,0,0\n300,0,0\n"
    exit: 2
    stderr_contains: ["eou: error: <stdin>", "no slot: expected metadata '# slot_north_m: N'"]
    stdout_empty: true
  - name: run-offset-missing-file
    args: [run, --follow, --model, tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml, --survey, tests/data/clearance/surveys/reference-well.csv, --idle-timeout, "0.1", --offset, tests/data/clearance/surveys/no-such-well.csv]
    exit: 2
    stderr_contains: ["tests/data/clearance/surveys/no-such-well.csv"]
    stdout_empty: true
  - name: run-clearance-options-need-offset
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, surveys/iscwsa-1.csv, --k, "3"]
    exit: 2
    stderr_contains: ["--k, --sigma-pa, --surface-margin and the hole diameters apply to the clearance against offsets; expected --offset OFFSET"]
    stdout_empty: true
  - name: run-offset-not-with-per-term
    args: [run, --per-term, --model, tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml, --survey, tests/data/clearance/surveys/reference-well.csv, --offset, tests/data/clearance/surveys/01-well.csv]
    exit: 2
    stderr_contains: ["--offset adds clearance columns to the station table; it cannot be combined with --per-term"]
    stdout_empty: true
  - name: run-offset-program-needs-offset-model
    args: [run, --leg, "tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml:end", --survey, tests/data/clearance/surveys/reference-well.csv, --offset, tests/data/clearance/surveys/01-well.csv]
    exit: 2
    stderr_contains: ["--offset-model", "expected --offset-model FILE with --offset"]
    stdout_empty: true
  - name: run-tolerance-status-column
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --tolerance, "h=1m", --tolerance-policy, capability]
    stdin: "# latitude_deg: 60\n# gravity_mps2: 9.80665\n# btotal_nT: 50000\n# dip_deg: 72\n# declination_deg: -4\nmd,inc,azi\n0,0,0\n300,0,0\n600,0,0\n"
    exit: 1
    stdout_contains: ["# tolerances: h=1m (judged at K = 2 sigma)", "# tolerance policy: capability", ",flags,status\n", ",,\n", ",,exceeded h=1m\n"]
    stderr_contains: ["eou: alert: <stdin>:8: MD 300 m: tolerance h=1m exceeded (capability value"]
  # --- survey rules (docs/cli.md) ---
  - name: survey-no-header-columns
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "depth_x,foo,bar\n0,0,0\n"
    exit: 2
    stderr_contains: ["<stdin>:1:1: header has no MD column", "no inclination column", "no azimuth column"]
  - name: survey-md-not-increasing
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --btotal, "50000", --dip, "72", --declination, "0"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n30,2,0\n"
    exit: 2
    stderr_contains: ["<stdin>:4:1: MD = 30 is not greater than the previous station's"]
    stdout_empty: true
  - name: survey-inc-out-of-range
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,181,0\n60,-1,0\n"
    exit: 2
    stderr_contains: ["<stdin>:3:4: inclination = 181; must be in [0, 180] degrees", "<stdin>:4:4: inclination = -1"]
  - name: survey-not-a-number
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,12..5,0\n"
    exit: 2
    stderr_contains: ["<stdin>:3:4: column 'inc': cannot parse \"12..5\" as a number"]
  - name: survey-not-finite
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,nan,0\n60,1,inf\n"
    exit: 2
    stderr_contains: ["<stdin>:3:4: column 'inc': nan is not a finite number", "<stdin>:4:6: column 'azi': inf is not a finite number"]
  - name: survey-field-count
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,1\n"
    exit: 2
    stderr_contains: ["<stdin>:3:1: row has 2 fields; the header has 3"]
  - name: survey-empty
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "# only a comment\n"
    exit: 2
    stderr_contains: ["<stdin>:1:1: no header row"]
  - name: survey-no-stations
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "md,inc,azi\n"
    exit: 2
    stderr_contains: ["<stdin>:1:1: no stations"]
  - name: survey-bad-metadata
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "# dip_deg: seventy\n# depth_unit: yards\nmd,inc,azi\n0,0,0\n"
    exit: 2
    stderr_contains: ["<stdin>:1:1: metadata 'dip_deg': cannot parse \"seventy\"", "<stdin>:2:1: metadata 'depth_unit' = \"yards\"; expected m, ft or usft"]
  - name: survey-semicolon-and-azimuth-wrap
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --btotal, "50000", --dip, "72", --declination, "0"]
    stdin: "md;inc;azi\n0;0;0\n30;10;-90\n60;10;630\n"
    exit: 0
    stdout_contains: ["\n30,10,270,", "\n60,10,270,"]
  - name: survey-missing-file
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, no/such/file.csv]
    exit: 2
    stderr_contains: ["no/such/file.csv: cannot open survey file"]
  - name: magnetic-survey-needs-declination
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --azimuth-reference, magnetic, --btotal, "50000", --dip, "72"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stderr_contains: ["azimuths are magnetic but no declination is given"]
  # --- IPM rules (docs/ipm-yaml.md §11) ---
  - name: ipm-unknown-format
    args: [run, --model, tests/cli/models/bad-format.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/bad-format.yaml:1:13: ipm_format = 2; this version of eou reads ipm_format 1"]
  - name: ipm-missing-id
    args: [run, --model, tests/cli/models/missing-id.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/missing-id.yaml:3:3: model: missing 'id'"]
  - name: ipm-empty-terms
    args: [run, --model, tests/cli/models/empty-terms.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/empty-terms.yaml:3:8: 'terms' must be a non-empty list"]
  - name: ipm-duplicate-code
    args: [run, --model, tests/cli/models/duplicate-code.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/duplicate-code.yaml:5:12: duplicate term code 'DRFR'"]
  - name: ipm-wrong-unit-dimension
    args: [run, --model, tests/cli/models/wrong-dimension.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/wrong-dimension.yaml:7:11: term ABZ: magnitude is an angle but weighting ABZ needs an acceleration (m/s2, mg"]
  - name: ipm-unknown-unit
    args: [run, --model, tests/cli/models/unknown-unit.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/unknown-unit.yaml:4:", "unknown unit \"degrees\""]
  - name: ipm-unknown-key
    args: [run, --model, tests/cli/models/unknown-key.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/unknown-key.yaml:4:", "unknown key 'magnitdue' in a term"]
  - name: ipm-formula-syntax
    args: [run, --model, tests/cli/models/bad-formula.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/bad-formula.yaml:6:20: formula \"Sin(Inc\""]
  - name: ipm-formula-unknown-variable
    args: [run, --model, tests/cli/models/unknown-variable.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/unknown-variable.yaml:6:20: formula \"Sin(Incl)\"", "Unexpected token"]
  - name: ipm-negative-magnitude
    args: [run, --model, tests/cli/models/negative.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/negative.yaml:4:", "must be >= 0"]
  - name: ipm-formula-assignment
    args: [run, --model, tests/cli/models/formula-assignment.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/formula-assignment.yaml:7:", "assignment '=' at character 7", "read-only"]
    stdout_empty: true
  - name: ipm-duplicate-key
    args: [run, --model, tests/cli/models/duplicate-key.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/duplicate-key.yaml:5:1: duplicate key 'model'"]
    stdout_empty: true
  - name: survey-reversal-refused
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --btotal, "50000", --dip, "72", --declination, "0"]
    stdin: "md,inc,azi\n0,90,0\n100,90,0\n110,90,180\n"
    exit: 2
    stderr_contains: ["<stdin>:4:", "from MD 100 m to 110 m reverses the hole direction"]
    stdout_empty: true
  - name: survey-near-reversal-horizontal-turn
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --btotal, "50000", --dip, "72", --declination, "0"]
    stdin: "md,inc,azi\n0,90,0\n10,90,179.9999999\n"
    exit: 0
    # chord 2(L/β)sin(β/2) along the bisector, by hand with 30-digit arithmetic: N 5.6e-09,
    # E 6.366197727, TVD 0 m. N and TVD come out as rounding noise below 1e-6 m: the bisector of
    # two nearly opposite tangents is conditioned as ε/|t1 + t2| (tests/unit/survey_test.cpp);
    # before the chord form the station was 9e7 m away.
    stdout_contains: ["\n10,90,179.9999999,0,6.366197727,4."]
  - name: ekf-work-bounded
    args: [ekf, --scenario, tests/data/ekf/good_minimal.yaml, --runs, "100000000"]
    exit: 2
    stderr_contains: ["tests/data/ekf/good_minimal.yaml: ", "filter steps", "--max-work"]
    stdout_empty: true
  # One validation of the resolved well parameters, whatever their source, naming the source.
  - name: parameter-dip-from-survey-metadata
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --btotal, "50000", --declination, "0"]
    stdin: "# dip_deg: 90\nmd,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stderr_contains: ["<stdin>: ", "dip_deg = 90 (from '# dip_deg:' in the survey); must be in (-90, 90) deg"]
    stdout_empty: true
  # Physical ranges: gravity given as 1 (meaning "1 g") or Btotal in uT is refused, not used.
  - name: parameter-gravity-out-of-earth-range
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --btotal, "50000", --dip, "72", --declination, "0", --gravity, "1e308"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stderr_contains: ["gravity_mps2 = 1e+308 (from --gravity); must be in [9.7, 9.9] m/s2"]
    stdout_empty: true
  - name: parameter-btotal-in-microtesla-from-metadata
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --dip, "72", --declination, "0"]
    stdin: "# btotal_nT: 50\nmd,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stderr_contains: ["btotal_nT = 50 (from '# btotal_nT:' in the survey); must be in [10000, 100000] nT"]
    stdout_empty: true
  # eou survey resolves its reference from its options and the raw log's metadata: the same
  # range rules apply (a "1 g" gravity or a field in uT was used as the QC reference before).
  - name: survey-raw-gravity-out-of-range
    args: [survey, "-", --gravity, "1", --dip, "60", --declination, "0"]
    stdin: "md,gx_mps2,gy_mps2,gz_mps2,bx_nT,by_nT,bz_nT\n0,0,0,9.8,20000,0,45000\n"
    exit: 2
    stderr_contains: ["gravity_mps2 = 1 (from --gravity); must be in [9.7, 9.9] m/s2"]
    stdout_empty: true
  - name: survey-raw-btotal-metadata-out-of-range
    args: [survey, "-", --dip, "60", --declination, "0"]
    stdin: "# btotal_nT: 50\nmd,gx_mps2,gy_mps2,gz_mps2,bx_nT,by_nT,bz_nT\n0,0,0,9.8,20000,0,45000\n"
    exit: 2
    stderr_contains: ["<stdin>: btotal_nT = 50 (from '# btotal_nT:' in the log); must be in [10000, 100000] nT"]
    stdout_empty: true
  - name: parameter-dip-from-model
    args: [run, --model, tests/cli/models/dip-90-parameter.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stderr_contains: ["tests/cli/models/dip-90-parameter.yaml: ", "dip_deg = 90 (from the model's parameters); must be in (-90, 90) deg"]
    stdout_empty: true
  - name: parameter-dip-command-line-wins
    args: [run, --model, tests/cli/models/dip-90-parameter.yaml, --survey, "-", --dip, "72"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n"
    exit: 0
  - name: parameter-negative-running-speed
    args: [run, --model, tests/cli/models/negative-running-speed.json, --survey, surveys/iscwsa-1.csv, --latitude, "60"]
    exit: 2
    stderr_contains: ["tests/cli/models/negative-running-speed.json: ", "gyro.running_speed = -2743.2 m/h; must be > 0"]
    stdout_empty: true
  - name: datasheet-error-names-the-datasheet
    args: [model, from-datasheet, tests/cli/models/datasheet-zero-speed.yaml, --output, "-"]
    exit: 2
    stderr_contains: ["tests/cli/models/datasheet-zero-speed.yaml:16:26: deployment.running_speed.value must be > 0"]
    stdout_empty: true
  - name: datasheet-gyro-drift-from-in-run-instability
    # turn-on bias 1 deg/s (3600 deg/h) is not the drift: the in-run 36 deg/h is (docs/datasheet.md)
    args: [model, from-datasheet, tests/cli/models/datasheet-consumer-mems.yaml, --output, "-"]
    exit: 0
    stdout_contains: ["# gyro drift from bias_instability (in-run), not bias 1 deg/s (line 8, turn-on)", "GXYZ-GD, description: \"gyro drift accumulated since initialisation\", recurrence: {type: drift, factor: xyz}, magnitude: 36, unit: \"deg/hr\"", "first_station_full_interval: true", "{code: DRFS, description: \"depth reference error\", weighting: DREF, magnitude: 0.02, unit: \"m\", propagation: S}", "code: AXYZ-XYRN", "code: GXYZ-MISD"]
    stderr_contains: ["eou: warning: tests/cli/models/datasheet-consumer-mems.yaml: consumer MEMS: the 1-sigma gyro azimuth error (drift 36 deg/hr, angle random walk 0.6 deg/sqrt(hr)) reaches 5 deg after 7.97 min of running (15.9 m at 120 m/hr)"]
  - name: datasheet-rejects-rate-random-walk-by-name
    args: [model, from-datasheet, tests/cli/models/datasheet-rate-random-walk.yaml, --output, "-"]
    exit: 2
    stdout_empty: true
    stderr_contains: ["tests/cli/models/datasheet-rate-random-walk.yaml:7:21: gyro.rate_random_walk: not modelled", "K t^(3/2)/sqrt(3)"]
  - name: datasheet-model-first-interval-in-full
    # iPST-RQH, vertical, 20 m: INC-ACC 0.25 deg over the whole interval (20 x 0.25 deg = 0.0872665 m)
    # and the 100 ug accelerometer bias (20 m x 1e-4 rad = 0.002 m): cov_nn = 0.0872665^2 + 0.002^2, 2-sigma 0.17458 m
    args: [run, --model, models/ipst-rqh.yaml, --survey, "-", --latitude, "52", --format, csv]
    stdin: "md,inc,azi\n0,0,0\n20,0,0\n"
    exit: 0
    stdout_contains: ["\n20,0,0,0,0,20,0.007619435495,0,0,0,0,0,0.1745787558,"]
  - name: ipm-yaml-syntax
    args: [run, --model, tests/cli/models/yaml-syntax.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["tests/cli/models/yaml-syntax.yaml:", "YAML syntax error"]
  - name: ipm-singular-warning
    args: [run, --model, tests/cli/models/no-singular.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 0
    stderr_contains: ["eou: warning: tests/cli/models/no-singular.yaml:6:", "divides by sin(Inc) but the term has no 'singular' block"]
  - name: bad-option
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, surveys/iscwsa-1.csv, --format, xml]
    exit: 2
    stderr_contains: ["eou: error:", "--format"]
  - name: ipm-inclination-range-warning
    args: [run, --model, tests/cli/models/inc-range.yaml, --survey, surveys/thesis-wellbore-2.csv]
    exit: 0
    stderr_contains: ["eou: warning: surveys/thesis-wellbore-2.csv:", "3 station(s) outside the model's valid inclination range [0, 10] deg (first at MD 16 m)"]
  - name: gyro-needs-time-base
    args: [run, --model, tests/cli/models/gyro-no-time.yaml, --survey, surveys/thesis-wellbore-1.csv]
    exit: 2
    stderr_contains: ["eou: error:", "GXYZ-GD"]
  - name: non-finite-absurd-depth
    # MD 1e300 m overflows the m² covariance: exit 2, named station, the depth blamed (not the model).
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-", --btotal, "50000", --dip, "70", --declination, "0"]
    stdin: "md,inc,azi\n0,0,0\n1e300,10,20\n"
    exit: 2
    stderr_contains: ["eou: error: <stdin>:3: the covariance is not finite at MD 1e+300 m (inclination 10 deg); depths this large overflow a double in m²"]
  - name: non-finite-huge-magnitude
    # A magnitude whose square overflows: exit 2, the station named, the model blamed.
    args: [run, --model, tests/cli/models/huge-magnitude.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,90,0\n"
    exit: 2
    stderr_contains: ["eou: error: <stdin>:3: the covariance is not finite at MD 30 m (inclination 90 deg); a term magnitude or weighting function of the model overflows here"]
  # --- magnetic reference (docs/magnetic-reference.md) ---
  - name: magref-help
    args: [magref, --help]
    exit: 0
    stdout_contains: ["--lat", "--lon", "--alt", "--date", "--allow-extrapolation", "--format"]
  - name: magref-header
    args: [magref, --lat, "60.4", --lon, "2.8", --date, "2026-03-15", --format, csv]
    exit: 0
    stdout_contains: ["# model: WMM-2025 (epoch 2025, released 11/13/2024, valid 2025 to 2030; built in", "date 2026-03-15 = 2026.2", "btotal_nT,dip_deg,declination_deg,horizontal_nT,north_nT,east_nT,down_nT"]
  - name: magref-outside-validity
    args: [magref, --lat, "60.4", --lon, "2.8", --date, "2024-12-31"]
    exit: 2
    stderr_contains: ["outside the validity of WMM-2025 (2025.0 to 2030.0)", "--allow-extrapolation"]
    stdout_empty: true
  - name: magref-extrapolated
    args: [magref, --lat, "60.4", --lon, "2.8", --date, "2024-12-31", --allow-extrapolation, --format, json]
    exit: 0
    stdout_contains: ["EXTRAPOLATED"]
    stderr_contains: ["extrapolated"]
  - name: magref-bad-date
    args: [magref, --lat, "60.4", --lon, "2.8", --date, "2026-02-30"]
    exit: 2
    stderr_contains: ["--date = \"2026-02-30\": invalid date: day 30 of month 2"]
  - name: run-magnetic-model
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --magnetic-model, wmm2025, --latitude, "60.4", --longitude, "2.8", --date, "2026-03-15"]
    stdin: "md,inc,azi\n0,0,0\n30,10,45\n"
    exit: 0
    stdout_contains: ["# magnetic reference: WMM-2025 (epoch 2025, built in", "(altitude not given: 0 assumed)", "used for btotal, dip, declination"]
  - name: run-magnetic-metadata-explicit-wins
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --btotal, "50000"]
    stdin: "# magnetic_model: wmm2025\n# latitude_deg: 60.4\n# longitude_deg: 2.8\n# altitude_m: 30\n# survey_date: 2026-03-15\nmd,inc,azi\n0,0,0\n30,10,45\n"
    exit: 0
    stdout_contains: ["btotal 50000 nT,", "used for dip, declination; explicit btotal kept", "30 m above WGS-84"]
  - name: run-magnetic-model-needs-site
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --magnetic-model, wmm2025, --latitude, "60.4"]
    stdin: "md,inc,azi\n0,0,0\n30,10,45\n"
    exit: 2
    stderr_contains: ["needs the site and date: give --longitude (metadata longitude_deg), --date (metadata survey_date)"]
  - name: run-magnetic-model-old-date
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --magnetic-model, wmm2025]
    stdin: "# latitude_deg: 60.4\n# longitude_deg: 2.8\n# survey_date: 2019-06-01\nmd,inc,azi\n0,0,0\n30,10,45\n"
    exit: 2
    stderr_contains: ["outside the validity of WMM-2025", "--allow-extrapolation"]
  - name: survey-bad-survey-date
    args: [run, --model, models/iscwsa-mwd-rev4.yaml, --survey, "-"]
    stdin: "# survey_date: 15/03/2026\nmd,inc,azi\n0,0,0\n"
    exit: 2
    stderr_contains: ["<stdin>:1:1: metadata 'survey_date' = \"15/03/2026\"; expected a date YYYY-MM-DD"]
  - name: survey-raw-help
    args: [survey, --help]
    exit: 0
    stdout_contains: ["--axes", "--qc", "--reject", "--specific-force", "--magnetic-model"]
  - name: survey-raw-qc-exclusive
    args: [survey, "-", --qc, "g=3mg", --qc-from-model, models/iscwsa-mwd-rev5.yaml]
    stdin: "md,gx_g,gy_g,gz_g\n0,0,0,1\n"
    exit: 2
    stderr_contains: ["excludes"]
  - name: survey-raw-bad-qc
    args: [survey, "-", --qc, "b=300mT"]
    stdin: "md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n0,0,0,1,1,1,1\n"
    exit: 2
    stderr_contains: ["--qc 'b=300mT': expected the field limit in nT or uT"]
  # --- survey programs (docs/survey-program.md) ---
  - name: run-program-three-legs
    args: [run, --program, tests/data/program/a12.program.yaml]
    exit: 0
    stdout_contains: ["# program: Well A-12 plan (3 legs; R per station, S per leg, W and G per well)", "# leg 1 (gyro top hole): GYRO-NS (id A020Gb, hash ", "stations after tie-on to MD 900 m", "# leg 3 (MWD run 2): ISCWSA MWD Rev5.11", ",axis_3_inc,leg,flags\n", "\n900,", "\n2820,"]
  - name: run-leg-options-per-term
    args: [run, --leg, "models/iscwsa-mwd-rev5.yaml:1500", --leg, "models/iscwsa-mwd-rev4.yaml:end", --survey, surveys/iscwsa-1.csv, --per-term]
    exit: 0
    stdout_contains: ["md,leg,term,cov_nn", "\n2100,1,DSFS,", "\n2100,2,DSFS,", "\n2100,well,DSTG,", "\n2100,well,DECG,", "\n2100,,TOTAL,"]
  - name: run-program-leg-without-station
    args: [run, --leg, "models/iscwsa-mwd-rev5.yaml:1000", --leg, "models/iscwsa-mwd-rev5.yaml:1010", --leg, "models/iscwsa-mwd-rev4.yaml:end", --survey, surveys/iscwsa-1.csv]
    exit: 2
    stdout_empty: true
    stderr_contains: ["surveys/iscwsa-1.csv:46: leg 2 (to MD 1010 m) covers no station"]
  - name: run-program-station-below-last-leg
    args: [run, --leg, "models/iscwsa-mwd-rev5.yaml:1000", --survey, surveys/iscwsa-1.csv]
    exit: 2
    stdout_empty: true
    stderr_contains: ["surveys/iscwsa-1.csv:46: station at MD 1020 m is below the last leg of the program (leg 1 ends at MD 1000 m)"]
  - name: run-program-unknown-key
    args: [run, --program, tests/data/program/bad-key.program.yaml, --survey, surveys/iscwsa-1.csv]
    exit: 2
    stdout_empty: true
    stderr_contains: ["tests/data/program/bad-key.program.yaml:3:63: unknown key 'legs[0].colour'; expected model, to_md or name"]
  - name: run-program-and-model
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --leg, "models/iscwsa-mwd-rev5.yaml:end", --survey, surveys/iscwsa-1.csv]
    exit: 2
    stderr_contains: ["--model and a survey program (--program/--leg) both given"]
  - name: run-leg-missing-model
    args: [run, --leg, "models/nope.yaml:end", --survey, surveys/iscwsa-1.csv]
    exit: 2
    stderr_contains: ["model 'models/nope.yaml' of this leg: cannot open model file"]
  - name: compare-program-against-one-model
    args: [compare, --program, tests/data/program/a12.program.yaml, --model, models/iscwsa-mwd-rev5.yaml, --survey, surveys/iscwsa-1.csv, --tolerance, "h=1%", --budget, --policy, capability]
    exit: 1
    stdout_contains: ["# program Well A-12 plan: 3 legs (GYRO-NS to 900 m, ISCWSA MWD Rev5.11 to 2800 m, ISCWSA MWD Rev5.11 to end), from tests/data/program/a12.program.yaml", "\nWell A-12 plan,surveys/iscwsa-1.csv,8000,", ",FAIL,capability,AMIL@leg3,", "\nISCWSA MWD Rev5.11,surveys/iscwsa-1.csv,8000,"]
  - name: compare-program-uses-its-survey
    args: [compare, --program, tests/data/program/a12.program.yaml, --tolerance, "h=200m", --policy, capability]
    exit: 0
    stdout_contains: ["\nWell A-12 plan,surveys/iscwsa-1.csv,8000,", ",PASS,capability\n"]
  - name: run-sidetrack-program
    args: [run, --program, tests/data/program/a12-st1.program.yaml]
    exit: 0
    stdout_contains: ["# program: Well A-12 ST1 (sidetrack of tests/data/program/a12.program.yaml) (3 legs;", "stations after MD 900 m to MD 2025 m", "# leg 3 (sidetrack MWD): ISCWSA MWD Rev5.11", "the KOP at MD 2025 m (interpolated on the parent by minimum curvature), 33 own stations below it", "\n2025,55,75,", "\n2040,55.5,77,"]
  - name: run-sidetrack-parent-cycle
    args: [run, --program, tests/data/program/loop-a.program.yaml]
    exit: 2
    stdout_empty: true
    stderr_contains: ["tests/data/program/loop-b.program.yaml:3:9: parent 'tests/data/program/loop-a.program.yaml' is already in this chain of sidetracks"]
  # --- tolerance policy (docs/cli.md "Tolerances"): a measured hole is judged as built ---
  - name: compare-as-built-default-fails-leaning-column
    args: [compare, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -t, "h=1:75"]
    exit: 1
    stdout_contains: ["# tolerance policy: as-built (measured deviation from a vertical design plus K sigma)", ",verdict,policy\n", ",h=1:75,1,FAIL,as-built\n"]
  - name: compare-capability-passes-leaning-column
    args: [compare, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -t, "h=1:75", --policy, capability]
    exit: 0
    stdout_contains: ["# tolerance policy: capability (K sigma of the instrument only", ",PASS,capability\n"]
  - name: compare-design-trajectory-is-named
    args: [compare, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -t, "h=1:75", --design, tests/data/tolerance/column-1in56.csv]
    exit: 0
    stdout_contains: ["as-built (measured deviation from the design (design trajectory tests/data/tolerance/column-1in56.csv)", ",PASS,as-built\n"]
  - name: compare-design-count-mismatch
    args: [compare, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -s, tests/data/tolerance/vertical-20m.csv, -s, tests/data/tolerance/vertical-20m.csv, -t, "h=1:75", --design, tests/data/tolerance/vertical-20m.csv, --design, tests/data/tolerance/vertical-20m.csv]
    exit: 2
    stderr_contains: ["--design is given 2 times for 3 surveys; give it once (for every survey) or once per --survey"]
  - name: overlap-judges-columns-as-built
    args: [overlap, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -s, tests/data/tolerance/column-1in56.csv, --spacing, 0.5m, --diameter, 0.88m, --min-overlap, 0.1m, -t, "h=1:75"]
    exit: 1
    stdout_contains: ["# column 1 tolerances (as-built): FAIL first exceeded at MD 1 m; worst utilisation 1.334 (h=1:75)", "# pair 1-2: PASS"]
  # A column read from stdin is judged from the survey the run holds (stdin is read once).
  - name: overlap-judges-a-column-from-stdin
    args: [overlap, -m, models/rst-inclinometer-probe.yaml, -s, "-", -s, tests/data/tolerance/column-1in56.csv, --spacing, 0.5m, --diameter, 0.88m, --min-overlap, 0.1m, -t, "h=1:75"]
    stdin: "# hole: C7\n# A soil-mixing column leaning 1:56 towards azimuth 45 (constant inclination atan(1/56)) below a vertical first interval; 20 m, stations every 0.5 m.\nmd,inc,azi\n0,0.000000,45\n0.5,1.023030,45\n1,1.023030,45\n1.5,1.023030,45\n2,1.023030,45\n2.5,1.023030,45\n3,1.023030,45\n3.5,1.023030,45\n4,1.023030,45\n4.5,1.023030,45\n5,1.023030,45\n5.5,1.023030,45\n6,1.023030,45\n6.5,1.023030,45\n7,1.023030,45\n7.5,1.023030,45\n8,1.023030,45\n8.5,1.023030,45\n9,1.023030,45\n9.5,1.023030,45\n10,1.023030,45\n10.5,1.023030,45\n11,1.023030,45\n11.5,1.023030,45\n12,1.023030,45\n12.5,1.023030,45\n13,1.023030,45\n13.5,1.023030,45\n14,1.023030,45\n14.5,1.023030,45\n15,1.023030,45\n15.5,1.023030,45\n16,1.023030,45\n16.5,1.023030,45\n17,1.023030,45\n17.5,1.023030,45\n18,1.023030,45\n18.5,1.023030,45\n19,1.023030,45\n19.5,1.023030,45\n20,1.023030,45\n"
    exit: 1
    stdout_contains: ["# column 1 tolerances (as-built): FAIL first exceeded at MD 1 m; worst utilisation 1.334 (h=1:75)", "# column 2 tolerances (as-built): FAIL first exceeded at MD 1 m; worst utilisation 1.334 (h=1:75)", "# pair 1-2: PASS"]
  # --- inclinometer logs (docs/inclinometer.md): N readings are N intervals ---
  - name: batch-a0a180-and-displacement-agree
    args: [batch, tests/data/inclinometer-forms, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml]
    exit: 0
    stdout_contains: ["eou batch: 2 holes from 2 files"]
    file_contains:
      - file: "{tmp}/out/summary.csv"
        contains: ["\nHA,tests/data/inclinometer-forms/hole-a0a180.csv,a0a180,,5,11,0.0675,-0.022,0.0709947,0.000760769,70.4278,",
                   "\nHD,tests/data/inclinometer-forms/hole-displacement.csv,displacement,,5,11,0.0675,-0.022,0.0709947,0.000760769,70.4278,"]
      - file: "{tmp}/out/HA.csv"
        contains: ["\n0.5,", "\n5.5,"]
  - name: batch-a0a180-bottom-wheel
    args: [batch, tests/data/inclinometer-forms/hole-a0a180.csv, --reading-depth, bottom-wheel, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml]
    exit: 0
    file_contains:
      - file: "{tmp}/out/HA.csv"
        contains: ["\n0,", "\n5,"]
  # --- well parameters (docs/cli.md): every missing one in one message ---
  - name: missing-one-parameter-keeps-the-term-form
    args: [run, --model, models/iscwsa-mwd-rev5.yaml, --survey, "-", --btotal, "50000", --dip, "70"]
    stdin: "md,inc,azi\n0,0,0\n30,1,0\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["term ABXY-TI1S needs the declination, which is not given; expected --declination DEG on the command line, '# declination_deg: ...' in the survey, or 'declination_deg' under parameters in the model"]
  - name: missing-parameters-gyro-latitude-and-time
    args: [run, --model, models/owsg-gyro-ns-ct.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,30,45\n"
    exit: 2
    stderr_contains: ["well parameters are missing", "the latitude (needed by term", "give --latitude DEG"]
  # --- batch and eou's own output (docs/cli.md "Survey CSV") ---
  - name: batch-rerun-skips-earlier-output-in-the-tree
    args: [batch, tests/data/batch-rerun/site, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml]
    exit: 0
    stdout_contains: ["eou batch: 1 holes from 1 files; 0 unreadable"]
    stderr_contains: ["2 files in the input folders written by eou (an earlier batch's per-hole tables or summary, or eou run output) skipped: tests/data/batch-rerun/site/out/P7.csv, tests/data/batch-rerun/site/out/summary.csv"]
    file_contains:
      - file: "{tmp}/out/summary.csv"
        contains: ["\nP7,tests/data/batch-rerun/site/a0a180_hand.csv,a0a180,2026-03-02,3.5,8,0.0141992,-0.00999908,0.0173666,0.000154307,201.536,"]
  - name: batch-reads-its-per-hole-table-as-a-survey
    args: [batch, tests/data/batch-rerun/site/out/P7.csv, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml]
    exit: 0
    file_contains:
      - file: "{tmp}/out/P7.csv"
        contains: ["a station table of 'eou batch', read as a survey: md, inc, azi and tvd are used"]
      - file: "{tmp}/out/summary.csv"
        contains: ["\nP7,tests/data/batch-rerun/site/out/P7.csv,survey,2026-03-02,3.5,8,0.0141992,-0.00999908,0.0173666,0.000154307,201.536,"]
  - name: batch-reads-run-output-as-a-survey
    args: [batch, tests/data/batch-rerun/run-c7.csv, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml, -t, "h=1:75"]
    exit: 1
    file_contains:
      - file: "{tmp}/out/C7.csv"
        contains: ["a station table of 'eou run', read as a survey"]
      - file: "{tmp}/out/summary.csv"
        contains: ["\nC7,tests/data/batch-rerun/run-c7.csv,survey,,20,41,0.249342,0.249342,0.352622,0.00320165,56.7179,1.33434,h=1:75 at MD 20,FAIL,as-built,"]
  - name: batch-refuses-its-summary-by-name
    args: [batch, tests/data/batch-rerun/site/out/summary.csv, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml]
    exit: 2
    stderr_contains: ["tests/data/batch-rerun/site/out/summary.csv:1:1: this is the table of 'eou batch summary' (one row per hole), not an inclinometer log"]
  - name: batch-only-earlier-output-is-an-error
    args: [batch, tests/data/batch-rerun/site/out, --out-dir, "{tmp}/out", -m, models/rst-inclinometer-probe.yaml]
    exit: 2
    stderr_contains: ["no log files found (*.csv, *.txt, *.log, *.dat); 2 files in the input folders written by eou", "name a per-hole table as a file to read it as a survey"]
  - name: run-refuses-a-compare-table-as-survey
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, "-"]
    stdin: "# eou 0.1.0 compare\nmodel,survey,td\nm,s,20\n"
    exit: 2
    stderr_contains: ["<stdin>:1:1: this is the table of 'eou compare', not a survey"]
  - name: run-refuses-depths-in-cm
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/batch-rerun/run-c7-cm.csv]
    exit: 2
    stderr_contains: ["the table's depths are in cm (its '# units:' line); a survey is read in m, ft or usft"]
  # --- run output for reports (docs/cli.md "eou run"): --columns, --precision, --stations ---
  - name: run-columns-precision-stations
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --columns, "md,n,e,sigma,major", --precision, "4", --stations, "every:5m"]
    exit: 0
    golden_stdout: tests/cli/golden/run-columns-precision-stations.csv
  - name: run-columns-group-every-nth-markdown
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --stations, "every:10", --columns, "MD,position", --output-unit, cm, --format, md]
    exit: 0
    stdout_contains: ["- stations: stations 0, 10, 20, ... (every 10), and the last", "| md | north | east | tvd |\n|---|---|---|---|\n| 0 | 0 | 0 | 0 |\n| 500 | 5.996831963 | 5.996831963 | 499.925613 |", "| 2000 | 24.93416958 | 24.93416958 | 1999.686512 |\n"]
  - name: run-stations-md-list-json-cov-in-output-unit
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --stations, "md:0,1000,2000", --columns, "md,cov_nn", --output-unit, cm, --format, json]
    exit: 0
    stdout_contains: ["cov_* in cm2 (1 sigma)", "\"columns\": [\n    \"md\",\n    \"cov_nn\"\n  ]", "\"md\": 2000.0,\n      \"cov_nn\": 0.01281316606\n"]
  - name: run-stations-td-cov-m2-by-default
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --columns, "md,cov_nn", --stations, td]
    exit: 0
    stdout_contains: ["cov_* in m2 (1 sigma)", "\nmd,cov_nn\n20,1.281316606e-06\n"]
  - name: run-per-term-td-cov-in-mm2
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --per-term, --stations, td, --output-unit, mm]
    exit: 0
    stdout_contains: ["# units: md in mm; cov_* in mm2 (1 sigma)", "\n20000,TOTAL,1.281316606,"]
  - name: run-stations-md-without-station
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --stations, "md:10,10.25"]
    exit: 2
    stderr_contains: ["--stations md:10,10.25: no station at MD 10.25 (in the output unit); expected MDs of survey stations"]
  - name: run-columns-unknown
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --columns, "md,depth"]
    exit: 2
    stdout_empty: true
    stderr_contains: ["--columns: unknown column 'depth'; expected some of md, inc, azi", "or the short names n, e, v, sn, se, sv, major"]
  - name: run-stations-bad-form
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, --stations, "every:30furlong"]
    exit: 2
    stderr_contains: ["--stations every:30furlong: unknown unit 'furlong'"]
  - name: compare-rows-name-models-by-short-name
    args: [compare, -m, models/stim300.yaml, -m, models/mpu6500.yaml, -s, surveys/thesis-wellbore-1.csv, -t, h=5cm, --policy, capability]
    exit: 1
    stdout_contains: ["# model STIM300 (Sensonor): id STIM300, from models/stim300.yaml", "\nSTIM300 (Sensonor),surveys/thesis-wellbore-1.csv,", "\nMPU6500 (InvenSense),surveys/thesis-wellbore-1.csv,"]
  # --- exit codes per command (README "Errors and exit codes") ---
  - name: report-exit-1-when-a-tolerance-fails
    args: [report, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -t, "h=1:75", --date, D, -o, "{tmp}/r.md"]
    exit: 1
    file_contains:
      - file: "{tmp}/r.md"
        contains: ["verdict (as-built)", "| FAIL |"]
  - name: report-exit-0-when-met
    args: [report, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/tolerance/column-1in56.csv, -t, "h=1:75", --policy, capability, --date, D, -o, "{tmp}/r.md"]
    exit: 0
    file_contains:
      - file: "{tmp}/r.md"
        contains: ["verdict (capability)", "| PASS |"]
  # --- verdicts on stations outside the model's validity (docs/gyro-model.md §6): a FAIL whatever
  # the utilisation. The model is valid to 10 deg; the survey's last 3 stations are 10.3-12.9 deg
  # and h=5m is met everywhere (utilisation 0.42), so only the validity can fail the verdict.
  - name: compare-fails-stations-outside-validity
    args: [compare, -m, tests/cli/models/inc-range.yaml, -s, surveys/thesis-wellbore-2.csv, -t, "h=5m"]
    exit: 1
    stdout_contains: ["# validity: X on surveys/thesis-wellbore-2.csv: 3 station(s) outside the model's validity (inc-range; first at MD 16 m), verdict FAIL whatever the tolerances", ",0.4214243906,h=5m,,FAIL,as-built\n"]
    stderr_contains: ["eou: warning: X on surveys/thesis-wellbore-2.csv: 3 station(s) outside the model's validity (inc-range; first at MD 16 m): verdict FAIL"]
  - name: compare-passes-inside-validity
    args: [compare, -m, models/rst-inclinometer-probe.yaml, -s, surveys/thesis-wellbore-2.csv, -t, "h=5m"]
    exit: 0
    stdout_contains: [",PASS,as-built\n"]
  - name: batch-fails-stations-outside-validity
    args: [batch, surveys/thesis-wellbore-2.csv, --out-dir, "{tmp}/out", -m, tests/cli/models/inc-range.yaml, -t, "h=5m"]
    exit: 1
    file_contains:
      - file: "{tmp}/out/summary.csv"
        contains: [",0.421424,h=5m at MD 20; 3 station(s) outside the model's validity (inc-range) from MD 16,FAIL,as-built,"]
  - name: report-fails-stations-outside-validity
    args: [report, -m, tests/cli/models/inc-range.yaml, -s, surveys/thesis-wellbore-2.csv, -t, "h=5m", --date, D, -o, "{tmp}/r.md"]
    exit: 1
    file_contains:
      - file: "{tmp}/r.md"
        contains: ["| X | h=5m | 0.4214 | — | FAIL (3 station(s) outside the model's validity from MD 16.00 m) |"]
  - name: run-tolerance-fails-stations-outside-validity
    args: [run, -m, tests/cli/models/inc-range.yaml, -s, surveys/thesis-wellbore-2.csv, --tolerance, "h=5m"]
    exit: 1
    stdout_contains: ["\n14,", ",,\n16,", ",inc-range,outside validity\n18,", ",inc-range,outside validity\n"]
    stderr_contains: ["eou: alert: surveys/thesis-wellbore-2.csv:18: MD 16 m: outside the model's validity (inc-range): the tolerances are not shown to hold there"]
  - name: run-tolerance-passes-inside-validity
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, surveys/thesis-wellbore-2.csv, --tolerance, "h=5m"]
    exit: 0
  - name: overlap-column-fails-stations-outside-validity
    args: [overlap, -m, tests/cli/models/inc-range.yaml, -s, surveys/thesis-wellbore-2.csv, -s, surveys/thesis-wellbore-2.csv, --spacing, 0.5m, --diameter, 0.88m, --min-overlap, 0.1m, -t, "h=5m"]
    exit: 1
    stdout_contains: ["# column 1 tolerances (as-built): FAIL: 3 station(s) outside the model's validity (inc-range) from MD 16 m; worst utilisation 0.4214 (h=5m)"]
  # --- allan (docs/cli.md): why a minimum was not used, RRW or its absence, one unit per plot ---
  - name: allan-says-why-a-minimum-was-not-used
    args: [allan, -i, tests/data/allan-noise/gyro-rrw.csv]
    exit: 0
    stdout_contains: ["# gx: rate_random_walk = ", "# gy: bias instability: not used: the curve's minimum 0.0036538 deg/s at tau = 51.2 s (9 independent clusters) is confirmed only by longer taus with fewer than --min-terms 10 independent clusters", "# gy: rate random walk: not found", "# ax: bias instability: no interior minimum", "# ax: acceleration random walk: not found"]
  - name: allan-lower-min-terms-uses-the-minimum
    args: [allan, -i, tests/data/allan-noise/gyro-rrw.csv, -c, gy, --min-terms, "3"]
    exit: 0
    stdout_contains: ["# gy: bias_instability = ", "at tau = 51.2 s", "# gy: rate random walk: not found (no slope +1/2 region after the minimum at tau = 51.2 s"]
  - name: allan-one-unit-per-plot
    args: [allan, -i, tests/data/allan-noise/gyro-rrw.csv, --plot, "{tmp}/p.svg"]
    exit: 0
    stdout_contains: ["# plot: {tmp}/p.svg (deviation in deg/s; gx_dps, gy_dps)", "-m_s2.svg (deviation in m/s2; ax_mps2)"]
    file_contains:
      - file: "{tmp}/p.svg"
        contains: ["deviation (deg/s)"]
      - file: "{tmp}/p-m_s2.svg"
        contains: ["deviation (m/s2)"]
  # --- allan: bad rows of a log (CRLF, blank, comment and quoted lines) have the same file:line:col for every --jobs ---
  - name: allan-bad-rows-one-job
    args: [allan, -i, tests/data/allan-noise/bad-rows.csv, --jobs, "1"]
    exit: 2
    stdout_empty: true
    stderr_contains: ["tests/data/allan-noise/bad-rows.csv:7:12: column 'gx_dps': cannot parse \"1..5\" as a finite number\n", "tests/data/allan-noise/bad-rows.csv:8: expected 3 fields, found 2\n", "tests/data/allan-noise/bad-rows.csv:9:6: column 'gz_dps': cannot parse \"nan\" as a finite number\n"]
  - name: allan-bad-rows-two-jobs
    args: [allan, -i, tests/data/allan-noise/bad-rows.csv, --jobs, "2"]
    exit: 2
    stdout_empty: true
    stderr_contains: ["tests/data/allan-noise/bad-rows.csv:7:12: column 'gx_dps': cannot parse \"1..5\" as a finite number\n", "tests/data/allan-noise/bad-rows.csv:8: expected 3 fields, found 2\n", "tests/data/allan-noise/bad-rows.csv:9:6: column 'gz_dps': cannot parse \"nan\" as a finite number\n"]
  # --- vendor survey listings (docs/cli.md "Survey CSV") ---
  - name: survey-vendor-space-aligned-with-preamble
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/vendor-listings/space-aligned-m.txt, --columns, "md,north,east,sigma_n"]
    exit: 0
    stdout_contains: ["# survey: tests/data/vendor-listings/space-aligned-m.txt (4 stations, depths read in m)", "# well: A-12", "\n60,1.110466999,1.110466999,0.006824296394\n90,2.497837264,2.497837264,0.01022552648\n"]
    stderr_contains: ["space-aligned-m.txt:6: columns computed by the survey program are not used (eou computes positions from md, inc, azi): '+N/-S (m)', '+E/-W (m)', 'DLS (\u00b0/30m)'"]
  - name: survey-vendor-same-numbers-as-csv
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/vendor-listings/space-aligned-m-as-csv.csv, --columns, "md,north,east,sigma_n"]
    exit: 0
    stdout_contains: ["\n60,1.110466999,1.110466999,0.006824296394\n90,2.497837264,2.497837264,0.01022552648\n"]
  - name: survey-vendor-tab-brackets-feet
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/vendor-listings/tab-ft.txt, --columns, "md,north"]
    exit: 0
    stdout_contains: ["(3 stations, depths read in ft)", "# well: B-2", "\nmd,north\n0,0\n28.6512,0.2462241363\n"]
  - name: survey-vendor-feet-warning
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/vendor-listings/no-unit-looks-like-feet.txt, --columns, md]
    exit: 0
    stdout_contains: ["depths read in m)", "\n376\n"]
    stderr_contains: ["no-unit-looks-like-feet.txt: no depth unit is given (no --depth-unit, depth_unit metadata or unit in the MD column) and the course lengths (median 94) look like feet", "give --depth-unit ft if they are feet"]
  - name: survey-vendor-feet-given-no-warning
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/vendor-listings/no-unit-looks-like-feet.txt, --columns, md, --depth-unit, ft]
    exit: 0
    stdout_contains: ["depths read in ft)", "\n114.6048\n"]
  - name: survey-vendor-error-shows-the-header
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/vendor-listings/no-azimuth-column.txt]
    exit: 2
    stderr_contains: ["no-azimuth-column.txt:2:1: header has no azimuth column; expected one of azi, azim, az, azi_deg, Azi, 'Azi (deg)' (the header read at line 2: 'Measured Depth', 'Inclination', 'Bearing (deg)', columns separated by blanks)"]
  # --- site reports from inclinometer logs (eou report --logs) ---
  - name: report-site-from-inclinometer-folder
    args: [report, -m, models/rst-inclinometer-probe.yaml, --logs, tests/data/inclinometer-forms, -t, "h=1:75", --date, D, -o, "{tmp}/site.md"]
    exit: 0
    file_contains:
      - file: "{tmp}/site.md"
        contains: ["## Site summary", "*2 holes, 0 failing; model RST digital inclinometer probe", "| HA | 5.00 | 0.071 | 1:70 | 0.001 | 0.978 | PASS |", "| HD | 5.00 | 0.071 | 1:70 | 0.001 | 0.978 | PASS |", "## Hole HA (tests/data/inclinometer-forms/hole-a0a180.csv)"]
  - name: report-logs-and-survey-refused
    args: [report, -m, models/rst-inclinometer-probe.yaml, --logs, tests/data/inclinometer-forms, -s, tests/data/tolerance/vertical-20m.csv, -o, "{tmp}/r.md"]
    exit: 2
    stderr_contains: ["give --survey or --logs, not both"]
  - name: report-judges-a-hole-table-as-built
    args: [report, -m, models/rst-inclinometer-probe.yaml, -s, tests/data/batch-rerun/run-c7.csv, -t, "h=1:75", --date, D, -o, "{tmp}/r.md"]
    exit: 1
    stderr_contains: ["a station table of 'eou run', read as a survey"]
    file_contains:
      - file: "{tmp}/r.md"
        contains: ["| RST digital inclinometer probe (RST Instruments) | h=1:75 | 1.334 | 1.00 | FAIL |"]
  - name: run-stations-every-length-irregular
    args: [run, -m, models/rst-inclinometer-probe.yaml, -s, "-", --stations, "every:10m", --columns, md]
    stdin: "md,inc,azi\n0,0,0\n7,0,0\n12,0,0\n29,0,0\n31,0,0\n45,0,0\n"
    exit: 0
    stdout_contains: ["\nmd\n0\n12\n29\n31\n45\n"]
  - name: run-program-legs-by-column
    args: [run, --program, tests/data/program/a12-by-column.program.yaml]
    exit: 0
    stdout_contains: ["# leg 2 (mwd1): ISCWSA MWD Rev5.11", "stations after MD 900 m to MD 2790 m", "\n900,", "\n2820,"]
  - name: run-leg-column-unknown-name
    args: [run, --program, tests/data/program/a12-by-column.program.yaml, --survey, "-"]
    stdin: "md,inc,azi,leg\n0,0,0,gyro\n30,0,0,gyro\n60,1,10,mwd\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["<stdin>:4: leg 'mwd' is not a leg of the program; expected one of: gyro, mwd1, mwd2"]
  - name: run-leg-column-out-of-order
    args: [run, --program, tests/data/program/a12-by-column.program.yaml, --survey, "-"]
    stdin: "md,inc,azi,leg\n0,0,0,gyro\n30,0,0,gyro\n60,1,10,mwd1\n90,2,10,gyro\n120,3,10,mwd2\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["<stdin>:5: leg 'gyro' appears again below leg 'mwd1'"]
  - name: run-leg-column-missing
    args: [run, --program, tests/data/program/a12-by-column.program.yaml, --survey, "-"]
    stdin: "md,inc,azi\n0,0,0\n30,0,0\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["has no leg column; expected a leg (or tool) column, or to_md on every leg"]
  - name: report-program-legs-shaded
    args: [report, --program, tests/data/program/a12.program.yaml, --model, models/iscwsa-mwd-rev5.yaml, --survey, surveys/iscwsa-1.csv, -t, "h=1%", --policy, capability, --date, D, -o, "{tmp}/r.html"]
    exit: 1
    file_contains:
      - file: "{tmp}/r.html"
        contains: ["<td>program</td><td>tests/data/program/a12.program.yaml</td><td>Well A-12 plan (3 legs)</td>", "Program 2: Well A-12 plan", "Legs of Well A-12 plan: R random per station, S systematic per leg", ">leg 1 GYRO-NS</text>", ">leg 2 ISCWSA MWD Rev5.11</text>", ">leg 3 ISCWSA MWD Rev5.11</text>", "Leg model GYRO-NS"]
  - name: help-clearance-merge
    args: [clearance, merge, --help]
    exit: 0
    stdout_contains: ["--shard I/N", "shards", "--format", "--output"]
  - name: clearance-merge-refuses-a-table-without-shard-line
    args: [clearance, merge, "-"]
    stdin: "# eou clearance\noffset,sf,status\nb.csv,2,ok\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["<stdin>: no '# shard I/N: offsets A-B of M' line"]
  - name: clearance-merge-missing-shard
    args: [clearance, merge, "-"]
    stdin: "# shard 1/2: offsets 1-1 of 2\n# policy: stop if SF < 1; ok otherwise; exit 1 if any SF < 1\n# summary: a.csv: min SF 2\noffset,sf,status\na.csv,2,ok\n"
    exit: 2
    stdout_empty: true
    stderr_contains: ["missing shard 2/2"]
  - name: clearance-requires-reference
    args: [clearance, --offset, x.csv, --model, models/iscwsa-mwd-rev4.yaml]
    exit: 2
    stderr_contains: ["--reference", "is required"]
  - name: run-owsg-json-continuous-gyro-through-vertical
    args: [run, --model, tests/data/owsg/GYRO-NS-CT.json, --survey, surveys/iscwsa-1.csv, --running-speed, "2743.2"]
    exit: 2
    stdout_empty: true
    stderr_contains: ["term GXY-GD (continuous x/y gyro) runs at MD 30 m, where the hole is vertical and the term is undefined (it divides by sin of the inclination); expected a hybrid tool"]
  # --- a well and its sidetrack through --reference/--offset programs (docs/clearance.md §2.3) ---
  - name: clearance-sidetrack-program-deepest-common-point
    args: [clearance, --reference, tests/data/clearance/programs/reference.program.yaml, --offset, tests/data/clearance/programs/sidetrack.program.yaml]
    exit: 1
    stdout_contains: ["# sigma combination: deepest common point", "sidetrack of the reference at MD 900 m", "\ntests/data/clearance/programs/sidetrack.program.yaml,900,900,0,0,900,900,0,0,0,0,0,0,0.762,-0.6068571429,"]
  - name: clearance-sidetrack-of-another-well-refused
    args: [clearance, --reference, tests/data/clearance/surveys/reference-well.csv, --offset, tests/data/clearance/programs/sidetrack.program.yaml, --model, tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml]
    exit: 2
    stdout_empty: true
    stderr_contains: ["sidetrack.program.yaml:5:", "not of the reference tests/data/clearance/surveys/reference-well.csv"]
