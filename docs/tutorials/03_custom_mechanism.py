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
# # A custom mechanism
#
# Taglines are data: a mechanism is a list of taglines (anchor in the crane frame,
# pre-tension, band, attachment point on the hoist line). Here: four taglines, two to the
# payload and two to a point 0.3 m up the hoist line.

# %%
import matplotlib.pyplot as plt

import cditm
from cditm import Mechanism, Tagline

lines = (
    Tagline(name="A", anchor=(1.20, 0.30, 1.10), F_s=None, delta=6.0, attach=0.0),
    Tagline(name="B", anchor=(1.20, -0.30, 1.10), F_s=None, delta=6.0, attach=0.0),
    Tagline(name="C", anchor=(0.60, 0.40, 1.00), F_s=8.0, delta=3.0, attach=0.3),
    Tagline(name="D", anchor=(0.60, -0.40, 1.00), F_s=8.0, delta=3.0, attach=0.3),
)
mech = Mechanism(kind="custom", taglines=lines)
config = cditm.Config(theta1y_amp=6.0, theta1x_amp=3.0).replace(mechanism=mech)

# %% [markdown]
# The statics solves the pre-tensions left out (`F_s=None`), the minimum-norm non-negative
# solution of the horizontal balance:

# %%
st = cditm.solve_statics(config)
print(st.as_dict())

# %% [markdown]
# Run it, and against the CDITM and no taglines:

# %%
runs = {
    "custom": cditm.simulate(config, law="damping", t_end=30.0),
    "cditm": cditm.simulate(config, law="damping", t_end=30.0, mechanism="cditm"),
    "none": cditm.simulate(config, law="none", t_end=30.0, mechanism="none"),
}
for name, r in runs.items():
    s = r.metrics().swing
    tensions = [t for t in r.output_labels if t.startswith("T") and t[1:].isdigit()]
    print(f"{name:7s} psi_i range {s['psi_i'].range:6.3f} deg, "
          f"psi_o range {s['psi_o'].range:6.3f} deg, tensions {tensions}")

fig, ax = plt.subplots(figsize=(8, 3))
for name, r in runs.items():
    ax.plot(r.t, r["psi_o"], label=name)
ax.set(xlabel="t [s]", ylabel="psi_o [deg]", title="out-of-plane swing, 3 deg pitch + 6 deg roll")
ax.legend()
plt.show()

# %% [markdown]
# The tensions of the four taglines stay in their bands:

# %%
r = runs["custom"]
fig, ax = plt.subplots(figsize=(8, 3))
for k, name in enumerate(r.tagline_names):
    ax.plot(r.t, r[f"T{k + 1}"], label=f"T{k + 1} ({name})")
ax.set(xlabel="t [s]", ylabel="[N]")
ax.legend(ncol=4)
plt.show()
