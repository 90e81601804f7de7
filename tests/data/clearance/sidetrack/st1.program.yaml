# Its sidetrack, kicked off at the parent station at MD 2010 m.
program_format: 1
name: ST1
parent: parent.program.yaml
kop_md: 2010
survey: st1.csv
legs:
  - {model: ../../../../models/iscwsa-mwd-rev5.yaml, to_md: end, name: sidetrack MWD}
