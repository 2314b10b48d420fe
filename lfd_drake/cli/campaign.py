"""``lfd-drake campaign``."""

from __future__ import annotations

import argparse

CAMPAIGN_HELP = """\
Run seeded adversarial patients on the chapter 5 loop (the Quanser robot, the bounded
potential field, the velocity field and its tank) and book each case's energy from its logs,
independently of the passivity monitor: W_k = (J(q_k)ᵀF_k)ᵀ(q_k+1 − q_k) against
V = kinetic energy + U + S, over the whole case (a faulted reading has the joint path standing
in for it; only a blind step, with no estimate, would end the booking). Patients: multi-sines
to 20 N and 15 Hz, impulses to 150 N, pushes of 25–60 N, bang-bang, stiff springs, far starts.

  lfd-drake campaign --cases 100 --steps 0.5,1,2,5 --faults 80

prints, per step (ms): cases, the worst margin with its case and step, the tank's range, the
largest assistance force, the peak speed (against the station's speed limit), the cases
with a reading fault and the smallest share of a case the booking covers. --faults N adds N
cases at 1 ms with a plausible sensor fault (stuck, offset, jump or delayed end-effector
position or velocity) and prints, per kind: cases, found, not found, the worst margin over
each fault and the 0.1 s after it, the peak speed there and the most a fault raised it over
the same case without the fault. --json prints every case. Exit 0 when every case at steps
≤ 2 ms has margin ≥ −1e-9 J and the tank stayed in [0, S̄], and every fault case has margin
≥ −1e-3 J, the experiments' passivity tolerance (a reading within the consistency tolerances
is taken as the robot's: what it can unbalance is bounded, docs/passivity_and_safety.md).
"""


def main(args) -> int:
    import dataclasses
    import json

    from lfd_drake.analysis.campaign import (
        FAULT_TOLERANCE_J,
        run_campaign,
        run_fault_campaign,
    )
    from lfd_drake.systems.safety.limits import SafetyLimits

    if args.cases < 1:
        raise ValueError("--cases must be ≥ 1")
    if not 0 <= args.faults <= 10_000:
        raise ValueError(f"--faults must be within 0–10000 cases, got {args.faults}")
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
        f"{'faulted':>7} {'booked (min)':>12}"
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
            f"{sum(1 for r in mine if r.fault_steps):>7} "
            f"{min(r.booked_fraction for r in mine):>11.0%}"
        )
        if h <= 2e-3:
            good &= worst.margin_J >= -1e-9 and low >= -1e-9 and high <= 2.0 + 1e-9
    lines.append(
        f"speed limit {SafetyLimits().speed_limit.speed:g} m/s (damping above it, within the "
        "force limit); faulted: cases with a reading fault; booked: the share of a case's "
        "steps before its first blind one (no estimate)"
    )
    faults = run_fault_campaign(args.faults) if args.faults else []
    if faults:
        good &= min(f.case.margin_J for f in faults) >= -FAULT_TOLERANCE_J
        lines += fault_table(faults)
    if args.json:
        print(json.dumps([dataclasses.asdict(r) for r in rows + faults], indent=2))
    else:
        print("\n".join(lines))
    return 0 if good else 1


def fault_table(faults) -> list[str]:
    """Per fault kind and reading: cases, found, not found, worst margin, peak speed, and
    the most the fault raised the peak speed over the same case without it."""
    lines = [
        f"{'plausible fault':>24} {'cases':>5} {'found':>5} {'not found':>9} "
        f"{'worst margin (J)':>17} {'peak speed (m/s)':>16} {'its rise (m/s)':>14}"
    ]
    groups = {}
    for f in faults:
        groups.setdefault((f.fault.kind, f.fault.signal.removeprefix("end_effector_")), []).append(
            f
        )
    for (kind, signal), mine in sorted(groups.items()):
        found = sum(1 for f in mine if f.detected)
        lines.append(
            f"{kind + ' ' + signal:>24} {len(mine):>5} {found:>5} {len(mine) - found:>9} "
            f"{min(f.worst_margin_J for f in mine):>17.3g} "
            f"{max(f.peak_speed_mps for f in mine):>16.2f} "
            f"{max(f.peak_speed_mps - f.unfaulted_peak_speed_mps for f in mine):>14.3f}"
        )
    return lines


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
    parser.add_argument(
        "--faults", type=int, default=0, help="plausible-fault cases at 1 ms (0: none)"
    )
    parser.add_argument("--json", action="store_true", help="print every case as JSON")
