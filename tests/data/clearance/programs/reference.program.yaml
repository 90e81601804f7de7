# The standard-set reference well (../surveys/reference-well.csv) measured by one MWD run with
# the workbook's model (../iscwsa-mwd-rev4-clearance-set.yaml).
program_format: 1
name: reference
survey: ../surveys/reference-well.csv
legs:
  - {model: ../iscwsa-mwd-rev4-clearance-set.yaml, to_md: end, name: reference MWD}
