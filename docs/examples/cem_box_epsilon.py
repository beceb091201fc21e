"""Plans the CEM box and plots the epsilon histogram and epsilon against roll angle into
docs/images/cem_box_epsilon.png. The README shows this script (python/tests checks they agree).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/cem_box_epsilon.py
"""
import matplotlib
matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import graspsim

scene = graspsim.load_scene("scenes/cem_box.yaml")
result = graspsim.plan(scene, threads=2, keep_rejected=True)  # all 300 samples, seed 7
print(result.summary)

eps, roll = result.epsilon, np.degrees(result.roll)
usable, closure = result.usable, result.force_closure
fig, (hist, scatter) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
bins = np.linspace(eps[closure].min(), eps[closure].max(), 30)
hist.hist(eps[usable], bins=bins, color="tab:blue", label=f"usable ({usable.sum()})")
hist.hist(eps[closure & ~usable], bins=bins, color="tab:orange", alpha=0.7,
          label=f"force closure, hits an obstacle ({(closure & ~usable).sum()})")
hist.set(xlabel="epsilon", ylabel="grasps",
         title=f"CEM box: epsilon of {closure.sum()} force-closure grasps of {len(result)}")
hist.legend()
scatter.scatter(roll[~closure], eps[~closure], s=8, c="0.7", label="not force closure")
scatter.scatter(roll[closure & ~usable], eps[closure & ~usable], s=10, c="tab:orange",
                label="hits an obstacle")
scatter.scatter(roll[usable], eps[usable], s=12, c="tab:blue", label="usable")
scatter.axhline(0, color="k", lw=0.5)
scatter.set(xlabel="roll about the approach (deg)", ylabel="epsilon", xlim=(0, 360),
            xticks=range(0, 361, 60), title="epsilon against roll angle")
scatter.legend(loc="lower right")
fig.savefig("docs/images/cem_box_epsilon.png", dpi=110)
