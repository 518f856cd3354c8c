# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # First steps
#
# One simulation of the Table 1 default, what its result holds, a change of parameters and a
# figure. Run it as a notebook (`jupytext --to notebook 01_first_steps.py`) or as a script.

# %%
import matplotlib.pyplot as plt

import cditm

config = cditm.Config()  # Table 1 of the paper: units m, kg, N, deg, s
print(config.L_PD, config.m_P, config.F1s, config.theta1y_amp, config.period)

# %% [markdown]
# `cditm.simulate` integrates 30 s with the damping law of eq. (24) by default. The result
# follows SciPy's conventions (`t`, `y`, `success`, `message`) and names every output.

# %%
r = cditm.simulate(config, law="damping", t_end=30.0)
print(r.success, r.message)
print(r.t.shape, r.y.shape, r.state_labels[:4])
print(r.output_labels[:10])

# %% [markdown]
# The metrics of the evaluation window (after the first excitation period):

# %%
m = r.metrics()
for name, s in m.swing.items():
    print(f"{name:15s} max {s.max:7.3f}  min {s.min:7.3f}  range {s.range:7.3f}  "
          f"rms {s.rms:6.3f} deg")

# %% [markdown]
# With and without taglines, at 8 deg of roll:

# %%
roll8 = config.replace(theta1y_amp=8.0)
runs = {law: cditm.simulate(roll8, law=law) for law in ("none", "damping")}
fig, axes = plt.subplots(1, 2, figsize=(9, 3.2), sharey=True)
for ax, name in zip(axes, ["psi_i", "psi_i_inertial"], strict=True):
    for law, run in runs.items():
        ax.plot(run.t, run[name], label=law)
    ax.set(title=name, xlabel="t [s]")
axes[0].set_ylabel("[deg]")
axes[0].legend()
plt.show()

# %% [markdown]
# The reduction `1 - with/without` of the crane-frame swing range:

# %%
rng = {law: run.metrics().swing["psi_i"].range for law, run in runs.items()}
print(f"range without {rng['none']:.3f} deg, with {rng['damping']:.3f} deg, "
      f"reduction {1 - rng['damping'] / rng['none']:.1%}")

# %% [markdown]
# The result as an `xarray.Dataset`, units in the attributes:

# %%
ds = r.to_xarray()
print(ds["T1"].attrs, float(ds["T1"].max() - ds["T1"].min()))
