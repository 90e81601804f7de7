program_format: 1
legs:
  - {model: ../../../models/iscwsa-mwd-rev5.yaml, to_md: end, colour: red}
