name: seed_open
ground: none
objects: []
