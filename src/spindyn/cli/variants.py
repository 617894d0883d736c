"""``spindyn compare`` and ``spindyn study``: the Campbell diagrams of model variants overlaid
(the paper's Figures 8-11 as one command)."""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator
from typing import Any

from spindyn.cli.common import (
    add_fmax,
    add_measured,
    add_model_arguments,
    add_progress,
    add_speed_range,
    check_resources,
    fmax_hz,
    json_ready,
    load_model_arg,
    progress_stage,
    sweep_speeds,
    write_notes,
)
from spindyn.cli.outputs import open_outputs


class _StudyNames:
    """The names of ``spindyn.analyses.studies.STUDIES`` as argparse choices, looked up only when an
    argument is checked or the help is printed (building the parser imports no model code)."""

    def _names(self) -> tuple[str, ...]:
        from spindyn.analyses.studies import STUDIES

        return tuple(STUDIES)

    def __contains__(self, name: object) -> bool:
        return name in self._names()

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())


def register(sub: Any) -> None:
    p = sub.add_parser("compare", help="overlay the Campbell diagrams of model variants")
    _add_comparison_arguments(p)
    p.add_argument(
        "--variant",
        action="append",
        default=[],
        required=True,
        metavar='"NAME: PATH=VALUE; ..."',
        help="a named variant (repeatable); the unchanged model is added first unless a variant "
        "has no overrides",
    )
    p.set_defaults(func=run_compare)

    p = sub.add_parser("study", help="a named study of the paper (Figures 8-11)")
    _add_comparison_arguments(p)
    p.add_argument(
        "study",
        choices=_StudyNames(),  # type: ignore[arg-type]
        metavar="STUDY",
        help="which study (after MODEL): %(choices)s",
    )
    p.set_defaults(func=run_study)


def _add_comparison_arguments(p: Any) -> None:
    add_model_arguments(p)
    add_fmax(p)
    add_speed_range(p)
    add_measured(p)
    add_progress(p)
    p.add_argument(
        "--operating-rpm",
        type=float,
        default=None,
        metavar="R",
        help="speed of the table of every mode per variant (nearest solved speed; default: the "
        "model's [speed_range] operating_rpm, else the last speed)",
    )


def run_compare(args: argparse.Namespace) -> int:
    """``spindyn compare MODEL --variant "NAME: PATH=VALUE; ..." ...``."""
    from spindyn.analyses.studies import Variant, parse_variant

    variants = [parse_variant(v) for v in args.variant]
    if all(v.overrides for v in variants):
        variants.insert(0, Variant("as given"))
    return _run_comparison(args, variants, "Campbell diagrams of model variants")


def run_study(args: argparse.Namespace) -> int:
    """``spindyn study MODEL {nonlinearity, flexibility, shaft-bc, disk-only}``."""
    from spindyn.analyses.studies import STUDIES

    description, variants = STUDIES[args.study]
    return _run_comparison(args, list(variants), f"{args.study}: {description}")


def _run_comparison(args: argparse.Namespace, variants: list[Any], title: str) -> int:
    from spindyn.analyses.campbell import modes_to_solve
    from spindyn.analyses.measurements import read_measured_csv
    from spindyn.analyses.studies import (
        TABLE_COLUMNS,
        compare,
        comparison_table,
        format_comparison_table,
        write_rows_atomic,
    )
    from spindyn.plotting import plot_comparison

    fmax = fmax_hz(args)
    base = load_model_arg(args)
    operating_rpm = args.operating_rpm if args.operating_rpm is not None else base.operating_rpm
    speeds = sweep_speeds(args, base)
    measured = read_measured_csv(args.measured) if args.measured else None
    with open_outputs(args.out) as outputs:  # checked and created before any solving
        n_solved = modes_to_solve(args.modes)
        check_resources(args, base.build_system(), len(speeds) * len(variants), n_solved)
        with progress_stage(args, f"{args.command}: variants x speeds") as update:
            comparison = compare(
                args.model,
                variants,
                speeds,
                n_modes=args.modes,
                solver=args.solver,
                base_overrides=list(args.set or []),
                operating_rpm=operating_rpm,
                max_frequency_hz=fmax,
                progress=update,
            )
        table = comparison_table(comparison, operating_rpm)
        comparison.save(outputs.temp_for("compare.csv"))
        write_rows_atomic(outputs.temp_for("compare_table.csv"), table, TABLE_COLUMNS)
        ax = plot_comparison(
            comparison,
            measured=measured,
            title=f"{comparison.model_name}: {title}",
            max_frequency_hz=fmax,
        )
        outputs.save_figure(ax.figure, "compare.png")
        write_notes(args, outputs)
        files = outputs.commit()
    if args.json:
        payload = {
            "model": comparison.model_name,
            "variants": [
                {
                    "name": name,
                    "speed_rpm": r.spin_speed_rpm,
                    "tracks": [
                        {"label": lab, "freq_hz": r.frequency_hz[:, t]}
                        for t, lab in enumerate(r.track_labels)
                    ],
                }
                for name, r in zip(comparison.variant_names, comparison.results, strict=True)
            ],
            "table": table,
            "files": files,
        }
        print(json.dumps(json_ready(payload)))
    else:
        print(f"model: {comparison.model_name}")
        print(f"variants: {len(comparison.variant_names)}")
        for k, name in enumerate(comparison.variant_names, start=1):
            print(f"variant [{k}]: {name}")
        print(format_comparison_table(comparison, table))
        for path in files:
            print(f"wrote: {path}")
    return 0
