# A large part: a 2 m round bar 35 mm across held 0.3 m from its middle with the
# Cylindrical Power Grip from above (docs/images/hand/: the old pictures framed the whole bar
# and the hand was a speck; the new ones frame the hand and the bar near it).
name: long_bar
units: m

part:
  mesh: meshes/long_bar.obj
  pose:
    position: [0, 0, 0.5]
  mass_kg: 2.0

grip: Cylindrical Power Grip
approach:
  point: [0.3, 0, 0.0175]        # top of the bar, 0.3 m from the middle (part frame)

planner:
  seed: 1
  grasps: 100
  rank_by: natural               # the most human-like grasp first

render:
  view: iso
