program_format: 1
name: loop A
parent: loop-b.program.yaml
kop_md: 100
survey: a12-st1.csv
legs:
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: end}
