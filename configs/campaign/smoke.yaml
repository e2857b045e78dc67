# A campaign small enough for the test suite: generated worlds only, flown
# with ground-truth odometry so that a run takes seconds (tests/campaign).
name: smoke
pipeline: ../faults/base.yaml
seeds: 2
max_time: 120
randomise:
  wind_speed: [0.0, 1.0]
  hardware:
    wind_gust_sigma: [0.0, 0.3]
worlds:
  - {name: pillar_forest, generate: pillar_forest, size: [20, 14, 6], density: 0.3}
  - {name: rooms, generate: rooms, size: [16, 12, 4], density: 0.3}
