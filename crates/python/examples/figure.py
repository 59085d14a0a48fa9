"""The figure of docs/python.md: the receiver's one-third-octave velocity levels of the reference
case (total, quasi-static, dynamic) and, shaded, P5–P95 of a 16-run study varying the wheel's
lateral offset and the nose tip's lowering; beside it the contact forces over the passage.

    python crates/python/examples/figure.py docs/python/worked-example.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import crossvib
import crossvib.study


def main(out: str) -> None:
    r = crossvib.run(crossvib.defaults())
    study = crossvib.study.uncertainty(
        crossvib.defaults(),
        {"wheel.lateral_offset": "uniform:-0.003:0.003", "crossing.geometry.nose_tip_lowering": "normal:0.005:0.0005"},
        samples=16,
        seed=1,
        method="lhs",
    ).to_dict()
    bands = study["ground_bands"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    ax.fill_between(study["band_hz"], [np.nan if v is None else v for v in bands["p5"]], [np.nan if v is None else v for v in bands["p95"]], color="tab:blue", alpha=0.2, label="P5–P95, 16 runs")
    ax.semilogx(r.band_hz, r.total_db, "o-", color="tab:blue", label="total")
    ax.semilogx(r.band_hz, r.quasi_static_db, "--", color="tab:green", label="quasi-static")
    ax.semilogx(r.band_hz, r.dynamic_db, ":", color="tab:red", label="dynamic")
    ax.set(xlabel="one-third-octave band [Hz]", ylabel="L_v [dB re 1e-9 m/s]", title=f"receiver at {r.scenario['receiver']['distance']:g} m")
    ax.set_ylim(bottom=max(-10, np.nanmin(r.total_db) - 5))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    names = r.section("contact")["contact_names"]
    for name, f in zip(names, r.contact_force_n):
        bx.plot(r.contact_t_s, f / 1e3, label=name)
    bx.set(xlabel="t [s] (0: the leading wheelset at the crossing)", ylabel="contact force [kN]", title="contact forces at the crossing", xlim=(0, 0.25))
    bx.grid(True, alpha=0.3)
    bx.legend()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/python/worked-example.png")
