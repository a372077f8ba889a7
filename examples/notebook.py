# %% [markdown]
# # The docking mission from Python
#
# A notebook in the percent format (`# %%` cells): VS Code and PyCharm run it cell by cell,
# `jupytext --to notebook examples/notebook.py` makes it an .ipynb, and `python examples/notebook.py`
# runs it whole. Run it from the folder that `auv-cosim examples DIR` wrote (DIR/examples, DIR/fmus).
# docs/python-api.md describes the calls.

# %%
from pathlib import Path

import matplotlib.pyplot as plt

import auv_cosim

OUT = Path("out/notebook")

# %% [markdown]
# ## One run: the docking mission of chapter 5 under sliding-mode control

# %%
smc = auv_cosim.simulate("examples/docking.toml", output=OUT / "smc")
print(smc.status, "-", smc.reason)
df = smc.df  # indexed by time [s]; one column per logged signal
df[["plant.x", "plant.y", "plant.z", "plant.u"]].describe()

# %% [markdown]
# ## The path, north up, from the DataFrame; the units come with it

# %%
figure, ax = plt.subplots(figsize=(6, 6))
ax.plot(df["plant.y"], df["plant.x"], label="smc")
ax.set_xlabel(f"east y [{smc.units['plant.y']}]")
ax.set_ylabel(f"north x [{smc.units['plant.x']}]")
ax.set_aspect("equal")
ax.legend()
figure.savefig(OUT / "path.png", dpi=100)

# %% [markdown]
# ## Two laws compared: the same mission under higher-order sliding-mode control

# %%
hosmc = auv_cosim.simulate("examples/docking.toml", output=OUT / "hosmc",
                           set={"controller.heading_law": "hosmc", "controller.depth_law": "hosmc"})
runs = {"smc": smc, "hosmc": hosmc}
figure, (rudder, depth) = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
for law, run in runs.items():
    rudder.plot(run.df.index, run.df["controller.delta_r"], label=law)
    depth.plot(run.df.index, run.df["plant.z"], label=law)
rudder.set_ylabel(f"rudder delta_r [{smc.units['controller.delta_r']}]")
depth.set_ylabel(f"depth z [{smc.units['plant.z']}]")
depth.invert_yaxis()  # NED: z grows downwards
depth.set_xlabel("time [s]")
rudder.legend()
figure.savefig(OUT / "laws.png", dpi=100)

# %%
for law, run in runs.items():
    rms = (run.df["controller.delta_r"] ** 2).mean() ** 0.5
    print(f"{law:6} {run.status}: {run.reason}; rudder RMS {rms:.4f} {run.units['controller.delta_r']}")
