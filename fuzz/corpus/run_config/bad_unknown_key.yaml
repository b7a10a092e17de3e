depth:
  modle: sensor
