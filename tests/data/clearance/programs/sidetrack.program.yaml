# A synthetic sidetrack of the reference well kicked off at MD 900 m (the parent is vertical
# there), measured by one MWD run with the same model.
program_format: 1
name: sidetrack
parent: reference.program.yaml
kop_md: 900
survey: sidetrack.csv
legs:
  - {model: ../iscwsa-mwd-rev4-clearance-set.yaml, to_md: end, name: sidetrack MWD}
