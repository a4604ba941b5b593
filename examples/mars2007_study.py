"""The ACAPS 1.1 Mars 2007 aerocapture study, end to end, with acaps.

Reproduces the thesis's workflow (Leszczynski, NPS 1998): fly the nominal
entry, look at the post-flight views, the 3-D globe and the orbit after
exit, find the entry corridor at the ACAPS limits (100 W/cm², 10 g,
125 km minimum apoapsis), target a 375–425 km apoapsis window (gamma), and
compare fidelity degrees. Every figure is saved in OUT (default
out/mars2007).

    pip install "./crates/acaps-py[plot]"
    python examples/mars2007_study.py [OUT]

The globe is written as a self-contained HTML page (open it in a browser to
rotate, zoom and play the animation). With headless Chromium installed, it
is also saved as a PNG (``--screenshot``).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import acaps  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def screenshot(html: Path, png: Path) -> bool:
    """A PNG of the globe page by headless Chromium, if it is installed."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        return False
    subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                    "--enable-unsafe-swiftshader", "--hide-scrollbars", "--window-size=1100,800",
                    "--virtual-time-budget=15000", f"--screenshot={png}", html.as_uri()],
                   capture_output=True, timeout=180, check=False)
    return png.exists()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", nargs="?", default=str(ROOT / "out" / "mars2007"), help="output directory")
    parser.add_argument("--screenshot", action="store_true", help="also save the globe as PNG (headless Chromium)")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    def save(fig, name):
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        print(f"  wrote {out / name}")

    # 1. The nominal flight (ACAPS inputs, fidelity 3).
    mission = acaps.Mission.from_toml(ROOT / "missions" / "mars2007.toml")
    print(mission)
    t = acaps.simulate(mission)
    print(t)
    s = t.summary
    print(f"  minimum altitude {s['min_altitude_m'] / 1e3:.2f} km at {s['time_of_min_altitude_s']:.1f} s, "
          f"peak {s['max_g_load']:.2f} g, {s['max_heat_rate_w_cm2']:.2f} W/cm², heat load {s['heat_load_j_cm2']:.0f} J/cm²")

    # 2. The post-flight views.
    save(acaps.plot.state(t), "state.png")
    save(acaps.plot.heating(t), "heating.png")
    save(acaps.plot.g_load(t), "g_load.png")
    save(acaps.plot.controls(t), "controls.png")

    # 3. The orbit after exit and the ΔV still needed.
    o, dv = t.orbit, t.delta_v
    print(f"  orbit after exit: {o['type']}, apoapsis {o['apoapsis_altitude_m'] / 1e3:.1f} km, "
          f"periapsis {o['periapsis_altitude_m'] / 1e3:.1f} km, period {o['period_s'] / 3600:.2f} h, "
          f"i {o['inclination_deg']:.2f}°; ΔV aerocapture {dv['aerocapture_m_s']:.1f} m/s, "
          f"circularisation at apoapsis {dv['apoapsis_burn_m_s']:.1f} m/s")

    # 4. The globe: the pass (atmosphere ×10), the orbit, day and night at LMST 12.
    fig = acaps.globe(t, exaggeration=10)
    fig.write_html(out / "globe.html")
    print(f"  wrote {out / 'globe.html'}")
    if args.screenshot and screenshot(out / "globe.html", out / "globe.png"):
        print(f"  wrote {out / 'globe.png'}")

    # 5. The entry corridor at the ACAPS limits, and the target-apoapsis corridor.
    c = acaps.corridor(mission, max_heat_rate_w_cm2=100, max_g_load=10, min_apoapsis_altitude_m=125e3,
                       target_apoapsis_altitude_m=400e3, tolerance_deg=0.001)
    print(c)
    for bank in ("lift_up", "lift_down"):
        b = getattr(c, bank)
        print(f"  {bank}: upper dynamic {b['upper_dynamic_deg']:.3f}° ({b['binding']['upper_dynamic']}), "
              f"lower dynamic {b['lower_dynamic_deg']:.3f}° ({b['binding']['lower_dynamic']})")
    save(acaps.plot.corridor(c), "corridor.png")

    # 6. Gamma: the entry angles whose apoapsis lies in 375–425 km.
    g = acaps.gamma(mission, (375e3, 425e3), max_heat_rate_w_cm2=100, max_g_load=10)
    print(g)
    for bank in ("lift_up", "lift_down"):
        b = getattr(g, bank)
        if b["converged"]:
            print(f"  {bank}: γ in [{b['flight_path_angle_deg'][0]:.4f}°, {b['flight_path_angle_deg'][1]:.4f}°]")
        else:
            print(f"  {bank}: {b['miss_reason']}")

    # 7. Lift up from its lower to its upper dynamic bound: a sweep flown in parallel.
    lo, hi = c.lift_up["lower_dynamic_deg"], c.lift_up["upper_dynamic_deg"]
    angles = np.round(np.linspace(lo, hi, 5), 4)
    started = time.perf_counter()
    runs = acaps.sweep_flight_path_angle(mission, angles)
    print(f"  swept {len(runs)} entry angles in {1e3 * (time.perf_counter() - started):.1f} ms")
    save(acaps.plot.state(runs, title="Lift up, from the lower to the upper dynamic bound"), "sweep_state.png")

    # 8. Fidelity: ACAPS degree 2 (exponential density) against degree 5 (table, J2+J3).
    cmp = acaps.compare(mission, 2, 5)
    print(cmp)
    save(acaps.plot.compare(cmp), "compare.png")


if __name__ == "__main__":
    main()
