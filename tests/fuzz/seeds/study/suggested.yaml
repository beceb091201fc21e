template: cem_box.yaml
parts: [meshes/cylinder.stl]
approaches: {suggested: 3}
