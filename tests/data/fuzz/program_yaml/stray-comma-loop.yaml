# A three-leg program: gyro top holes/iscwsa-mwd-rev5.yaml, to_md: 2800}
 , MWD, second MWD run after a bit trip.
program_format: 1
name: Well A-12 ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿplan
survey: ../../../surveys/iscwsa-
s1vw.cell: {latitude_deg: 60, btotal_nT: 50000, dip_deg: 72, declination_deg: -4, convergence_deg: 0}
legs:
  - {model: ../../../models/owsg-gyro-ns.yaml, to_md: 900, name: gyro top hole}
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: 2800}
  - { 1model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: end, name: MWD run 2}
