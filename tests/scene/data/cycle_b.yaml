# Closes the cycle started by cycle_a.yaml.
include:
  - cycle_a.yaml
