# the helicopter as a table of trims (docs/helicopter.md, "Trim tables")
helicopter:
  trim_table: trims.csv
