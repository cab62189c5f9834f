# The default floating bridge: the E39 Bjornafjorden concept of 2019 (AMC), as estimated by
# freeboard. Every value is an estimate; docs/theory.md ("Bridge girder finite elements") gives
# the reasoning for each. Run:  freeboard modes examples/bjornafjorden-bridge.yml
name: bjornafjorden-bridge

# The pontoon type, the same at every station: the CFD report's 53.0 x 14.9 m circtangle at
# 5.0 m draft (3803 t displacement) with a 3.5 m freeboard (public project descriptions).
pontoon:
  shape: circtangle
  length: 53.0
  beam: 14.9
  draft: 5.0
  freeboard: 3.5

bridge:
  # About 38-40 pontoons at about 125 m over a 4.8-5 km crossing (public descriptions).
  pontoons: 38
  # 0 = 125 m x (pontoons + 1) = 4875 m between the abutments.
  length: 0
  # Curved in plan (public descriptions); R = 5000 m is freeboard's estimate.
  radius: 5000.0
  direction: 0.0
  # The pontoons equally spaced (no bridge.stations), each with its long axis across the girder
  # (headings 0). The girder's axis follows the default profile (no bridge.heights): 14 m above
  # still water along the floating part, rising over the first 1500 m to 36 m at the start, the
  # approach to the cable-stayed span over the navigation channel (1.5 % grade).
  headings: 0.0
  end_heights: [36.0, 14.0]
  # At least four elements per span (issue 6).
  elements_per_span: 4
  # A steel box girder about 4 m deep (public descriptions).
  girder_depth: 4.0
  # End-anchored concept: the abutments carry the transverse loads (fixed; `spring` with
  # bridge.start_spring / end_spring for abutments of a given stiffness).
  start: fixed
  end: fixed
  # Structural damping: none by default; fb_beam_rayleigh gives a and b from two damping ratios.
  rayleigh: [0.0, 0.0]
  # The section: 31 m wide at the top, 25 m at the bottom, 4 m deep; 20/14 mm deck, 16/12 mm
  # bottom, 14 mm webs with stiffeners (freeboard's plate estimate, docs/theory.md).
  girder:
    EA: 2.64e11
    EIy: 8.91e11
    EIz: 2.13e13
    GJ: 8.11e11
    mass: 16000.0
    polar: 1.32e6
    GAy: 6.35e10
    GAz: 1.50e10
  # Columns from the girder's underside to the pontoon deck: short (about 6-30 m) and stiff
  # against the 125 m spans, so rigid links (`beam` with bridge.column for their flexibility).
  columns: rigid

# In a bridge, springs.stiffness is a mooring at every pontoon: none here. Moorings at a few
# pontoons (a side-anchored concept) go in bridge.moorings, e.g.
#   moorings:
#     - {pontoon: 10, stiffness: [2.0e5, 4.0e5, 0, 0, 0, 0]}
# (the end-anchored concept of this example has none).
springs:
  stiffness: [0, 0, 0, 0, 0, 0]

# The pontoon's frequency-domain data, pontoon53 (the default, installed with freeboard:
# data/hydro/pontoon53): A(w), B(w) with the radiation memory as a state-space model, the
# excitation at each pontoon's heading, the .hst hydrostatics with the case's weight term.
# `wamit: none` gives the constant estimates of hydro.added_mass and hydro.damping instead.
hydro:
  wamit: data:hydro/pontoon53/pontoon53
  radiation_memory: true

# body.mass 0: each pontoon's displaced mass (3803 t) less its share of the girder's and
# columns' mass (the static reactions with the girder clamped at the pontoons: 2000 t at every
# pontoon of the uniform 125 m spans), so that no mass is counted twice (docs/theory.md).
body:
  mass: 0
