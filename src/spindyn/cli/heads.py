"""``spindyn heads MODEL``: a model with heads on its disks: the Campbell diagram with the
instability zones (divergence, flutter) marked, the zones' onsets and ends, and the frequency
response at a head (CSV + PNG; docs/heads.md)."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from spindyn.cli.common import (
    add_model_arguments,
    add_progress,
    add_speed_range,
    check_resources,
    json_ready,
    load_model_arg,
    parse_rpm_range,
    positive_hz,
    sweep_speeds,
)
from spindyn.cli.outputs import open_outputs
from spindyn.infra.errors import InputError


def register(sub: Any) -> None:
    p = sub.add_parser(
        "heads", help="disks with heads: Campbell diagram, instability zones, FRF at a head"
    )
    add_model_arguments(p)
    add_speed_range(p)
    p.add_argument(
        "--frf-head", metavar="NAME", help="head of the frequency response (default: the first)"
    )
    p.add_argument(
        "--frf-rpm",
        metavar="R",
        help="speed of the frequency response [rpm] (default: the model's [speed_range] "
        "operating_rpm, else the sweep's first speed)",
    )
    p.add_argument(
        "--frf-max-hz",
        type=positive_hz("--frf-max-hz", "3000"),
        default=3000.0,
        metavar="HZ",
        help="upper frequency of the frequency response at the head (default 3000)",
    )
    add_progress(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from spindyn.analyses.campbell import modal_result
    from spindyn.analyses.heads_basis import head_parts
    from spindyn.analyses.heads_frf import head_frequency_response, head_vector
    from spindyn.analyses.heads_stability import head_stability
    from spindyn.plotting import plot_frf, plot_heads_campbell

    model = load_model_arg(args)
    speeds = sweep_speeds(args, model)
    frf_rpm = float(speeds[0]) if model.operating_rpm is None else model.operating_rpm
    if args.frf_rpm is not None:
        one = parse_rpm_range(args.frf_rpm)
        if one.size != 1:
            raise InputError(f"--frf-rpm {args.frf_rpm}: fix: give one speed, e.g. --frf-rpm 5400")
        frf_rpm = float(one[0])
    system = model.build_system()
    heads = [sub.name for sub, _ in head_parts(system)]
    if not heads:
        raise InputError(
            f"{model.name}: the model has no [[heads]]; fix: add one (docs/heads.md) or use "
            "'spindyn campbell'"
        )
    frf_head = args.frf_head or heads[0]
    head_vector(system, frf_head)  # a bad name is reported before any solving
    with open_outputs(args.out) as outputs:  # checked and created before any solving
        check_resources(args, system, len(speeds), args.modes + 6, keep_shapes=True)
        result = head_stability(model, speeds, n_modes=args.modes, fallback_solver=args.solver)
        result.campbell.save(outputs.temp_for("heads_campbell.csv"))
        result.save_zones(outputs.temp_for("heads_zones.csv"))
        outputs.save_figure(plot_heads_campbell(result).figure, "heads_campbell.png")
        assert result.sweep is not None
        modes_at = result.sweep.at(frf_rpm)
        named = modal_result(system, modes_at, frf_rpm, keep_shapes=False)
        frf = head_frequency_response(
            system,
            frf_rpm,
            frf_head,
            max_frequency_hz=args.frf_max_hz,
            natural_frequency_hz=named.frequency_hz,
            mode_labels=tuple(lab.label for lab in named.labels),
        )
        frf.save(outputs.temp_for("heads_frf.csv"))
        title = f"{model.name}: force on {frf_head} -> its displacement, {frf_rpm:g} rpm"
        outputs.save_figure(plot_frf(frf, title=title).figure, "heads_frf.png")
        files = outputs.commit()
    if args.json:
        payload = {
            "model": model.name,
            "speed_rpm": result.campbell.spin_speed_rpm,
            "zones": result.zone_rows(),
            "flutter_band_hz": result.flutter_band_hz,
            "frf_head": frf_head,
            "frf_rpm": frf_rpm,
            "frf_peaks": [{"label": lab, "freq_hz": f} for lab, f, _ in frf.peaks()],
            "files": files,
        }
        print(json.dumps(json_ready(payload)))
        return 0
    print(
        f"{model.name}: {len(heads)} heads, {len(speeds)} speeds, {result.campbell.n_tracks} lines"
    )
    print(
        f"flutter: the modes below {result.flutter_band_hz:.4g} Hz (0.9 of the lowest of the "
        "speeds' highest reported frequencies; more --modes reach higher)"
    )
    if not result.zones:
        print("no divergence or flutter in the sweep")
    for z in result.zones:
        start = "below the sweep" if math.isnan(z.start_rpm) else f"{z.start_rpm:.6g} rpm"
        end = "beyond the sweep" if math.isnan(z.end_rpm) else f"{z.end_rpm:.6g} rpm"
        print(
            f"  {z.kind:<10} {start} ... {end}  {z.label:<14} "
            f"max growth {z.max_growth_rate_1_s:.3g} 1/s"
        )
    print(f"wrote {', '.join(files)}")
    return 0
