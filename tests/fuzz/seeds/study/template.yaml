template: cylinder.yaml
parts: {glob: "meshes/*.stl", units: mm}
grips: [Cylindrical Power Grip]
approaches: [[0.01, 0, 0.15], [0, 0.02, 0.1]]
planner: {time_s: 2}
