# The paper's indoor flight in the simulator without its real-world
# artefacts (configs/profiles/ideal.yaml): exact-but-noisy sensors, as the
# simulator was before issue 23. Beside configs/indoor_gate.yaml (realistic)
# it shows what the artefacts cost: `kestrel compare` or docs/simulator.md.
include: [../indoor_gate.yaml, ../profiles/ideal.yaml]
name: indoor_gate_ideal
