# ISCWSA test well #1 (surveys/iscwsa-1.csv with a slot and a hole size) drilled with one MWD run.
program_format: 1
name: parent
survey: parent.csv
legs:
  - {model: ../../../../models/iscwsa-mwd-rev5.yaml, to_md: end, name: parent MWD}
