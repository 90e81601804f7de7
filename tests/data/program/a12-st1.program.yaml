# A sidetrack of the A-12 program: kicked off at MD 2025 m (between two parent stations).
program_format: 1
name: Well A-12 ST1
parent: a12.program.yaml
kop_md: 2025
survey: a12-st1.csv
legs:
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: end, name: sidetrack MWD}
