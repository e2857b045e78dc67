name: seed_rooms
generate: {kind: rooms, seed: 1, size: [16, 12, 4], density: 0.3}
