# The A-12 program with its legs placed by the survey's leg column instead of to_md.
program_format: 1
name: Well A-12 plan (leg column)
survey: a12-legs.csv
well: {latitude_deg: 60, btotal_nT: 50000, dip_deg: 72, declination_deg: -4, convergence_deg: 0}
legs:
  - {model: ../../../models/owsg-gyro-ns.yaml, name: gyro}
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, name: mwd1}
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, name: mwd2}
