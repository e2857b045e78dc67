name: seed_rubble
generate: {kind: rubble, seed: 3, size: [30, 20, 8], density: 0.5}
