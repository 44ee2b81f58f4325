"""The ``crowdsteer`` command: scenarios, simulate, bench."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from crowdsteer.scenario import ScenarioError
from crowdsteer.trajectories import TrajectoryError

USER_ERRORS = (ScenarioError, TrajectoryError)


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from crowdsteer.scenario import list_scenarios

    scenarios = list_scenarios()
    if args.json:
        print(json.dumps(scenarios, indent=2))
        return 0
    width = max(len(n) for n in scenarios)
    for name, desc in scenarios.items():
        print(f"{name:<{width}}  {desc}")
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from crowdsteer.episode import simulate
    from crowdsteer.scenario import load_scenario, replace_recorded_file
    from crowdsteer.viz import make_meshcat, plot_trajectories, write_meshcat_html

    scenario = load_scenario(args.scenario)
    if args.trajectories:
        scenario = replace_recorded_file(scenario, args.trajectories)
    meshcat = make_meshcat() if (args.html or args.meshcat) else None
    if meshcat is not None and args.meshcat:
        print(f"Meshcat (localhost only): {meshcat.web_url()}", file=sys.stderr)
    t0 = time.perf_counter()
    world, result = simulate(scenario, args.seed, args.controller, meshcat=meshcat)
    wall = time.perf_counter() - t0
    summary = result.summary()
    summary["controller"] = args.controller
    summary["wall_s"] = round(wall, 3)
    if args.plot:
        summary["plot"] = str(
            plot_trajectories(
                world.static_map, [result], args.plot, f"{scenario.name} seed {args.seed}"
            )
        )
    if args.html:
        summary["html"] = str(write_meshcat_html(meshcat, args.html))
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"{scenario.name} seed {args.seed} controller {args.controller}: "
            f"{summary['outcome']} after {summary['time_s']:.1f} s, "
            f"path {summary['path_length_m']:.2f} m, {summary['steps']} steps "
            f"({wall:.1f} s wall)"
        )
        for key in ("plot", "html"):
            if key in summary:
                print(f"  wrote {summary[key]}")
    if args.meshcat and sys.stdin.isatty():
        try:
            input("Meshcat is serving the replay; press Enter to quit. ")
        except (EOFError, KeyboardInterrupt):
            pass
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    if args.what == "sim":
        from crowdsteer.bench import bench_sim

        if args.steps < 1 or args.repeats < 1:
            raise ScenarioError("bench", "steps", "--steps and --repeats must be >= 1")
        out = bench_sim(args.scenario, args.steps, args.repeats, args.seed)
        if args.json:
            print(json.dumps(out))
        else:
            for k, v in out.items():
                print(f"{k:>24}: {v}")
        return 0
    raise SystemExit(f"unknown benchmark {args.what}")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="crowdsteer", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("scenarios", help="list the shipped scenarios")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_scenarios)

    s = sub.add_parser("simulate", help="run one episode headless")
    s.add_argument("scenario", help="shipped scenario name or path to a scenario YAML file")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--controller", default="goal", help="goal (naive go-to-goal)")
    s.add_argument("--html", type=Path, help="write a self-contained Meshcat HTML replay")
    s.add_argument("--plot", type=Path, help="write a top-down trajectory PNG")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument(
        "--trajectories",
        type=Path,
        help="ETH/UCY-format file for the recorded-crowd scene (replay)",
    )
    s.add_argument("--meshcat", action="store_true", help="serve a live view on localhost")
    s.set_defaults(func=_cmd_simulate)

    s = sub.add_parser("bench", help="speed benchmarks (JSON with --json)")
    s.add_argument("what", choices=["sim"])
    s.add_argument("--scenario", default="dense-ped")
    s.add_argument("--steps", type=int, default=300)
    s.add_argument("--repeats", type=int, default=3)
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_bench)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except USER_ERRORS as exc:
        print(f"crowdsteer: error: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:
        # Geometry and controller choices raise ValueError with a message for the user.
        print(f"crowdsteer: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
