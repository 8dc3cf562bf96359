helicopter:
  trim_table: trims.csv
