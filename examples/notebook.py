# %% [markdown]
# # A campaign from a notebook
#
# Submits a small plunging-airfoil campaign to a running `fsidoe serve`, watches its points finish through
# the event stream, reads them as a DataFrame, checks the thrust surrogate against the test points,
# predicts the thrust on a grid of the design box and plots it with its uncertainty.
#
# A plain script with cells (`# %%`, as VS Code, Spyder and jupytext read them); it runs as it is too:
#
#     fsidoe serve --db fsidoe.db &                       # any store; its solver runs the points
#     FSIDOE_TOKEN=$(fsidoe token --db fsidoe.db) python3 examples/notebook.py
#
# Settings from the environment: FSIDOE_URL (default http://127.0.0.1:8080), FSIDOE_TOKEN (submitting
# needs it), FSIDOE_PLOT (the PNG written, default thrust-map.png).

# %%
import os

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt
import numpy as np

from fsidoe import Client

client = Client(os.environ.get("FSIDOE_URL", "http://127.0.0.1:8080"), token=os.environ.get("FSIDOE_TOKEN"))
plot_file = os.environ.get("FSIDOE_PLOT", "thrust-map.png")
print("campaigns on the server:", [c["name"] for c in client.campaigns()])

# %% [markdown]
# The campaign: Strouhal number and thickness ratio of a flexible plate plunging in water, 12 training and
# 3 test points, each a short run of the panel method coupled to the beam (a fraction of a second).

# %%
NAME = "notebook-airfoil"
campaign = {
    "name": NAME,
    "case": "plunging_airfoil",
    "fixed": {"Re": 9000, "rho_star": 7.8, "h_a_star": 0.194, "nu": 0.3, "E_star": 2.1e10},
    "variables": [
        {"name": "St", "min": 0.075, "max": 0.4, "scale": "linear"},
        {"name": "h_s_star", "min": 5.6e-4, "max": 4.23e-3, "scale": "log"},
    ],
    "design": {"method": "fccd", "training_points": 12, "test_points": 3, "seed": 1},
    "solver": {
        "fluid": {"model": "panel2d", "panels": 20},
        "structure": {"model": "beam", "elements": 10},
        "coupling": {"method": "iqn-ils", "tolerance": 1e-6, "max_iterations": 200},
        "time": {"cycles": 1, "steps_per_cycle": 40, "average_last_cycles": 1},
        "ranks": 1,
        "timeout_s": 120,
    },
    "objectives": ["thrust", "bending_deg", "twist_deg", "n_fsi"],
    "executor": {"backend": "local", "slots": 2, "retries": 1},
}
posted = client.submit(campaign)  # submitting it again later changes nothing
runner = posted["runner"]
print(f"{NAME}: {posted['counts']['total']} points;",
      f"runner pid {runner['pid']}" if runner["started"] else f"no runner started: {runner['reason']}")

# %% [markdown]
# Watch: every point that finishes arrives as a `point_state` event. The server ends each stream after a
# while; the loop goes on after the last event it saw.

# %%
FINISHED = {"done", "failed", "timeout", "cancelled"}


def watch(name, after):
    """Prints each point as it finishes; returns the counts once no point is pending or running."""
    counts = client.campaign(name)["counts"]
    while counts["pending"] + counts["running"] > 0:
        for event in client.events(name, after=after):
            after = event.id
            if event.kind != "point_state" or event.data["state"] not in FINISHED:
                continue
            counts = client.campaign(name)["counts"]
            objectives = event.data.get("objectives", {})
            print(f"  {event.data['point']} {event.data['state']:9}"
                  f" thrust={objectives.get('thrust', float('nan')):.4g}"
                  f"  ({counts['done']}/{counts['total']} done)")
            if counts["pending"] + counts["running"] == 0:
                break
    return counts


counts = watch(NAME, posted["last_event"])
print(f"{NAME}: {counts['done']} done, {counts['failed']} failed, {counts['timeout']} timed out")

# %% [markdown]
# The points as a DataFrame: physical values and objectives as columns.

# %%
frame = client.points(NAME, as_frame=True)
print(frame[["role", "state", "physical.St", "physical.h_s_star", "objectives.thrust", "wall_s"]])

# %% [markdown]
# How far to trust the thrust surrogate: the ensemble's PRESS and its error at each test point, in % of
# the range of the training values.

# %%
thrust = client.validation(NAME, objective="thrust")["objectives"][0]
press = thrust["ensemble_press"]  # null above the ensemble's point limit for it
print(f"thrust surrogate v{thrust['version']}: ensemble PRESS", "-" if press is None else f"{press:.3g}")
for t in thrust["test_points"]:
    print(f"  {t['label']}: solver {t['computed']:.4g}, surrogate {t['predicted']:.4g} "
          f"± {t['uncertainty']:.2g} ({t['percent_of_range']:.2f} % of range)")

# %% [markdown]
# The thrust over the whole design box: 60 × 60 points in one call (the client batches to the server's
# limit), the thickness ratio on a log axis as the campaign scales it.

# %%
St, h = np.meshgrid(np.linspace(0.075, 0.4, 60), np.geomspace(5.6e-4, 4.23e-3, 60))
prediction = client.predict(NAME, "thrust", {"St": St.ravel(), "h_s_star": h.ravel()})
mean = prediction.mean.reshape(St.shape)
spread = prediction.uncertainty.reshape(St.shape)
print(f"predicted {mean.size} points with surrogate v{prediction.version}:",
      f"thrust {mean.min():.3g} to {mean.max():.3g}")

# %%
figure, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
for ax, values, title in ((axes[0], mean, "mean thrust"), (axes[1], spread, "uncertainty")):
    filled = ax.contourf(St, h, values, levels=20, cmap="viridis")
    figure.colorbar(filled, ax=ax)
    for role, marker in (("train", "o"), ("test", "^")):
        chosen = frame[frame["role"] == role]
        ax.scatter(chosen["physical.St"], chosen["physical.h_s_star"], marker=marker, c="white",
                   edgecolors="black", clip_on=False, zorder=3, label=f"{role} points")
    ax.set_yscale("log")
    ax.set_xlabel("St")
    ax.set_ylabel("h_s*")
    ax.set_title(f"{NAME}: {title}")
axes[0].legend(loc="upper left")
figure.savefig(plot_file, dpi=100)
plt.close(figure)
print("wrote", plot_file)
