# The indoor_gate mission with the realistic simulator profile (issue 23).
include: [../indoor_gate.yaml, ../profiles/realistic.yaml]
