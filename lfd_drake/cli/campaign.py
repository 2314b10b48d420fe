"""``lfd-drake campaign``."""

from __future__ import annotations

import argparse

CAMPAIGN_HELP = """\
Run seeded adversarial patients on the chapter 5 loop (the Quanser robot, the bounded
potential field, the velocity field and its tank) and book each case's energy from its logs,
independently of the passivity monitor: W_k = (J(q_k)ᵀF_k)ᵀ(q_k+1 − q_k) against
V = kinetic energy + U + S, up to the first sensor fault. Patients: multi-sines to 20 N and
15 Hz, impulses to 150 N, pushes of 25–60 N, bang-bang, stiff springs, far starts.

  lfd-drake campaign --cases 100 --steps 0.5,1,2,5

prints, per step (ms): cases, the worst margin with its case and step, the tank's range, the
largest assistance force, the peak speed (against the station's speed limit) and the
smallest share of a case the booking covers; --json prints every case. Exit 0 when every
case at steps ≤ 2 ms has margin ≥ −1e-9 J and the tank stayed in [0, S̄].
"""


def main(args) -> int:
    import dataclasses
    import json

    from lfd_drake.analysis.campaign import run_campaign
    from lfd_drake.systems.safety.limits import SafetyLimits

    if args.cases < 1:
        raise ValueError("--cases must be ≥ 1")
    try:
        steps = [float(v) * 1e-3 for v in args.steps.split(",")]
    except ValueError:
        raise ValueError(
            f"--steps: expected milliseconds like 0.5,1,2, got {args.steps!r}"
        ) from None
    if not all(0.1e-3 <= h <= 10e-3 for h in steps):
        raise ValueError("--steps: each step must be within 0.1–10 ms")
    rows = run_campaign(args.cases, steps, progress=None)
    good = True
    lines = [
        f"{'step':>6} {'cases':>5} {'worst margin (J)':>17} {'case':>16} {'at':>6} "
        f"{'tank min..max (J)':>19} {'max |F_c| (N)':>13} {'peak speed (m/s)':>16} "
        f"{'booked (min)':>12}"
    ]
    for h in steps:
        mine = [r for r in rows if r.time_step == h]
        worst = min(mine, key=lambda r: r.margin_J)
        low, high = min(r.tank_min_J for r in mine), max(r.tank_max_J for r in mine)
        lines.append(
            f"{1e3 * h:>4g}ms {len(mine):>5} {worst.margin_J:>17.3g} "
            f"{worst.kind + ' ' + str(worst.seed):>16} {worst.worst_step * h:>5.3f}s "
            f"{low:>9.4f}..{high:<9.4f} {max(r.peak_assistance_N for r in mine):>13.2f} "
            f"{max(r.peak_speed_mps for r in mine):>16.2f} "
            f"{min(r.booked_fraction for r in mine):>11.0%}"
        )
        if h <= 2e-3:
            good &= worst.margin_J >= -1e-9 and low >= -1e-9 and high <= 2.0 + 1e-9
    lines.append(
        f"speed limit {SafetyLimits().speed_limit.speed:g} m/s (damping above it, within the "
        "force limit); booked: the share of a case's steps before its first sensor fault"
    )
    if args.json:
        print(json.dumps([dataclasses.asdict(r) for r in rows], indent=2))
    else:
        print("\n".join(lines))
    return 0 if good else 1


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "campaign",
        help="adversarial patients on the chapter 5 loop, energy booked independently",
        description=CAMPAIGN_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--cases", type=int, default=100, help="cases per step (100)")
    parser.add_argument(
        "--steps", default="0.5,1,2", metavar="MS[,MS…]", help="plant steps in ms (0.5,1,2)"
    )
    parser.add_argument("--json", action="store_true", help="print every case as JSON")
