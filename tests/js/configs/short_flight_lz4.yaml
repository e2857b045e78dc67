# short_flight.yaml with the MCAP chunks in lz4.
include: short_flight.yaml
recorder:
  mcap_compression: lz4
