name: shipped
scenes: [cylinder.yaml, cem_box.yaml, tunnel_console.yaml]
grips: [Cylindrical Power Grip, Tip Pinch, Chuck Grip]
planner: {grasps: 50, seed: 3}
