"""``spindyn check MODEL``: every check a command would make, without its outputs: the file (all
of its problems), the assembly, the memory of the sweep, every speed-dependent bearing's grid
against the sweep's speeds (``hold_ends``), and the certified modes at the sweep's first and
last speed (docs/reliability.md, "What check checks"). A file ``check`` accepts does not fail on
input in a command that solves the same speeds with the same options."""

from __future__ import annotations

import argparse
import json
from typing import Any

from spindyn.cli.common import (
    add_json,
    add_model,
    add_modes,
    add_set,
    add_solver,
    add_speed_range,
    check_resources,
    format_table,
    json_ready,
    load_model_arg,
    sweep_speeds,
)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "check", help="validate a model file and summarise it, as a command would use it"
    )
    add_model(p)
    add_speed_range(
        p,
        "the speeds to check, as a command's --rpm (default: the model's [speed_range])",
    )
    add_modes(p)
    add_solver(p)
    p.add_argument(
        "--no-solve",
        action="store_true",
        help="skip the certified solves at the first and last speed (the file and the "
        "speed grids only)",
    )
    add_json(p)
    add_set(p)
    p.set_defaults(func=run)


def _speeds(args: argparse.Namespace, model: Any) -> Any:
    """The speeds a command would sweep (``sweep_speeds``: the films' rest state and every
    speed table applied), None if the model has no [speed_range] and no --rpm is given."""
    if args.rpm is None and model.default_speeds_rpm is None:
        return None
    return sweep_speeds(args, model)


def _certify_ends(
    args: argparse.Namespace, system: Any, speeds: Any, n_solved: int
) -> list[dict[str, Any]]:
    """The certified modes at the sweep's first and last speed, as many as a Campbell sweep of
    ``--modes`` lines solves (``n_solved``; ``sweep_modes``: a SolverError, exit code 1, where
    a path cannot certify)."""
    import numpy as np

    from spindyn.analyses.heads_reduced import paths_before
    from spindyn.infra.units import rpm_to_rad_s
    from spindyn.solvers.sweep import sweep_modes

    ends = sorted({float(speeds[0]), float(speeds[-1])})
    first = paths_before(system, args.solver)  # the heads' paths on a model with heads
    sets = sweep_modes(system, list(rpm_to_rad_s(ends)), n_solved, solver=args.solver, first=first)
    return [
        {
            "speed_rpm": rpm,
            "n_modes": int(modes.n_modes),
            "min_freq_hz": float(np.min(modes.frequencies_hz)),
            "max_freq_hz": float(np.max(modes.frequencies_hz)),
        }
        for rpm, modes in zip(ends, sets, strict=True)
    ]


def run(args: argparse.Namespace) -> int:
    from spindyn.analyses.campbell import modes_to_solve
    from spindyn.model import summarize
    from spindyn.model.speed_checks import speed_grids

    model = load_model_arg(args)
    summary = summarize(model)  # builds every part: the film tables, the synthesis
    system = model.build_system()
    speeds = _speeds(args, model)
    grids = speed_grids(model.spec, model.default_speeds_rpm)
    certified: list[dict[str, Any]] = []
    if speeds is not None:
        n_solved = modes_to_solve(args.modes)
        check_resources(args, system, len(speeds), n_solved)
        if not args.no_solve:
            certified = _certify_ends(args, system, speeds, n_solved)
    summary |= {
        "checked_speeds_rpm": None if speeds is None else [float(s) for s in speeds],
        "speed_grids": [vars(g) for g in grids],
        "certified": certified,
        "notes": list(getattr(args, "notes", [])),
    }
    if args.json:
        print(json.dumps(json_ready(summary)))
        return 0
    print(f"{args.model}: OK, model '{summary['model']}'")
    print(
        f"  {summary['n_parts']} parts, {summary['n_dofs']} DOFs after synthesis "
        f"({summary['n_substructure_dofs']} before); rotating mass "
        f"{1e3 * summary['rotating_mass_kg']:.2f} g, stationary mass "
        f"{1e3 * summary['stationary_mass_kg']:.2f} g"
    )
    rows = [
        (p["name"], p["category"], "rotating" if p["rotating"] else "stationary", p["n_dofs"],
         f"{1e3 * p['mass_kg']:.3f}")
        for p in summary["parts"]
    ]  # fmt: skip
    table = format_table(["part", "category", "frame", "DOFs", "mass (g)"], rows)
    print("\n".join("  " + line for line in table.splitlines()))
    for grid in grids:
        print(f"  {grid.describe()}")
    if speeds is None:
        print("  no [speed_range]: every command needs --rpm (give it to check those speeds)")
        return 0
    where = "--rpm" if args.rpm is not None else "[speed_range]"
    print(
        f"  speeds ({where}): {len(speeds)} from {speeds[0]:g} to {speeds[-1]:g} rpm, all on "
        "every bearing's grid"
    )
    for c in certified:
        print(
            f"  {c['speed_rpm']:g} rpm: {c['n_modes']} modes certified, {c['min_freq_hz']:.2f} "
            f"... {c['max_freq_hz']:.2f} Hz (--solver {args.solver})"
        )
    for film in summary["fdb"]:
        _print_fdb(film)

    return 0


def _print_fdb(film: dict[str, Any]) -> None:
    """The coupled FDB's equilibrium at each grid speed (docs/fluid-film.md §Q)."""
    w = film["static_load"]
    print(
        f"  fdb '{film['bearing']}': static load F = ({w[0]:.4g}, {w[1]:.4g}, {w[2]:.4g}) N, "
        f"M = ({w[3]:.3g}, {w[4]:.3g}) N m; the thrust film's K, C within "
        f"{100 * film['accuracy']:.3g} % (estimated), the journals' by the journal film's solver"
    )
    print(
        f"    {'rpm':>8} {'journal e/c':>14} {'thrust gap':>11} {'min film':>9} "
        f"{'friction':>9} {'thrust K/C error':>17}  (friction n/a: a journal film reports "
        "none)"
    )
    for s in film["speeds"]:
        ecc = "/".join(f"{e:.3f}" for e in s["journal_eccentricity_ratio"])
        err = s["thrust_estimated_rel_error"]
        worst = max(err["stiffness"], err["damping"])
        flag = "" if s["thrust_meets_accuracy"] else " (above target)"
        power = "n/a" if s["power_loss_w"] is None else f"{s['power_loss_w']:.4f}"
        print(
            f"    {s['speed_rpm']:>8.6g} {ecc:>14} {1e6 * s['thrust_gap_m']:>8.3f} um "
            f"{1e6 * s['min_film_m']:>6.3f} um {power:>7} W "
            f"{100 * worst:>14.2f} %{flag}"
        )
