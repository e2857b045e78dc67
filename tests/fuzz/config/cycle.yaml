# includes itself: an include cycle
include: [main.yaml]
seed: 1
