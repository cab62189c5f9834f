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
# Pinned to the model of the golden files (before pontoon53 was the default): the constant
# coefficients and each pontoon at its full displaced mass.
hydro:
  wamit: none
body:
  mass: 3803038.262061321
