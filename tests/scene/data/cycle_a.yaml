# Includes cycle_b.yaml, which includes this file again.
include: [cycle_b.yaml]
