name: tiny-bridge
bridge:
  pontoons: 3
  radius: 0
simulation:
  duration: 20
  dt: 0.1
waves:
  hs: 3.0
  seed: 7
