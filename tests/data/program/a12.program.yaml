# A three-leg program: gyro top hole, MWD, second MWD run after a bit trip.
program_format: 1
name: Well A-12 plan
survey: ../../../surveys/iscwsa-1.csv
well: {latitude_deg: 60, btotal_nT: 50000, dip_deg: 72, declination_deg: -4, convergence_deg: 0}
legs:
  - {model: ../../../models/owsg-gyro-ns.yaml, to_md: 900, name: gyro top hole}
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: 2800}
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: end, name: MWD run 2}
