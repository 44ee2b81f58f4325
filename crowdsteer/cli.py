"""The ``crowdsteer`` command and its subcommands (``crowdsteer --help``); the robot-facing ones
(export, drive-log, ros-bridge) are registered from ``crowdsteer.deploy.commands``."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from crowdsteer.cli_args import COUNT, SEED, Parser, int_at_least, path_with_suffix
from crowdsteer.deploy.commands import add_deploy_commands
from crowdsteer.errors import InputError
from crowdsteer.world.scenario import ScenarioError, expand_scenarios


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from crowdsteer.world.scenario import list_scenarios

    scenarios = list_scenarios()
    if args.json:
        print(json.dumps(scenarios, indent=2))
        return 0
    width = max(len(n) for n in scenarios)
    for name, desc in scenarios.items():
        print(f"{name:<{width}}  {desc}")
    return 0


def _wait_for_meshcat(serving: bool, what: str) -> None:
    """Keep the Meshcat server alive until Enter, only when a person is at a terminal."""
    if serving and sys.stdin.isatty():
        try:
            input(f"Meshcat is serving {what}; press Enter to quit. ")
        except (EOFError, KeyboardInterrupt):
            pass


def _cmd_simulate(args: argparse.Namespace) -> int:
    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.evaluation.viz import (
        decorate_replay,
        make_meshcat,
        plot_trajectories,
        write_meshcat_html,
    )
    from crowdsteer.world.scenario import load_scenario, replace_recorded_file

    scenario = load_scenario(args.scenario)
    if args.trajectories:
        scenario = replace_recorded_file(scenario, args.trajectories)
    meshcat = make_meshcat() if (args.html or args.meshcat) else None
    if meshcat is not None and args.meshcat:
        print(f"Meshcat (localhost only): {meshcat.web_url()}", file=sys.stderr)
    t0 = time.perf_counter()
    world, result = simulate(
        scenario, args.seed, args.controller, meshcat=meshcat, checkpoint=args.checkpoint,
        mcap=args.mcap,
    )  # fmt: skip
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
        decorate_replay(world, result)
        summary["html"] = str(write_meshcat_html(meshcat, args.html))
    if args.mcap:
        summary["mcap"] = str(args.mcap)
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
    _wait_for_meshcat(args.meshcat, "the replay")
    return 0


def _print(out: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:>24}: {v}")


def _cmd_train(args: argparse.Namespace) -> int:
    from crowdsteer.learn.device import check_device_recipe, resolve_device
    from crowdsteer.learn.train import Trainer
    from crowdsteer.learn.train_config import load_train_config

    overrides = {}
    if args.workers is not None:
        overrides["workers"] = args.workers
    if args.backend is not None:
        overrides["backend"] = args.backend
    if args.seed is not None:
        overrides["seed"] = args.seed
    cfg = load_train_config(args.config, overrides)
    if args.show_config:  # the config as training would run it: bases merged, defaults filled
        import yaml

        d = cfg.to_dict()
        print(f"# {d.pop('source')}: its bases merged, every default filled in")
        print(yaml.safe_dump(d, sort_keys=False, width=100), end="")
        return 0
    if args.out is None:
        raise ScenarioError("train", "--out", "required (the run folder), unless --show-config")
    device = resolve_device(args.device)  # before anything is written: one line, exit 2
    check_device_recipe(device, cfg)
    out = Path(args.out)
    latest = out / "checkpoints" / "latest.pt"
    if latest.exists() and not args.resume:
        raise ScenarioError(
            str(out), "--out", "holds a run already; pass --resume to continue it or pick another"
        )
    if cfg.backend == "ray" and args.ray_address:
        import os

        os.environ["RAY_ADDRESS"] = args.ray_address
    packed = out / "checkpoints" / "packed.pt"
    if args.resume and not latest.exists() and packed.exists():
        from crowdsteer.learn.pack import unpack_run

        unpack_run(out)
        print(f"{latest}: unpacked from {packed.name} (Adam's first moments restart at zero)")
    trainer = Trainer(cfg, out, resume=args.resume, device=device)
    last = trainer.run(stop_after=args.stop_after)
    print(
        f"trained {cfg.method}: {trainer.counters.iteration} iterations, "
        f"{trainer.counters.env_steps} env steps; last mean return "
        f"{last.get('ep_return', float('nan')):.2f}, "
        f"success {last.get('goal_rate', float('nan')):.2f}"
    )
    print(f"  checkpoint {latest}\n  reward curve {out / 'reward_curve.png'}")
    print(f"  tensorboard --logdir {out / 'tensorboard'} --host localhost")
    return 0


def _cmd_pack(args: argparse.Namespace) -> int:
    from crowdsteer.learn.pack import size_mb, write_pack

    path = write_pack(args.out, args.to)
    src = args.out / "checkpoints" / "latest.pt"
    print(f"packed {src} -> {path} ({size_mb(path)} MB); resume with: "
          f"crowdsteer train --config C --out {path.parent.parent} --resume")  # fmt: skip
    return 0


def _parse_list(text: str, what: str) -> list[str]:
    items = [t.strip() for t in text.split(",")]
    if not any(items):
        raise InputError(f"--{what} needs at least one name")
    if not all(items):
        raise InputError(f"--{what} has an empty name in {text!r} (names are comma-separated)")
    return items


def _check_teacher(method: str, scenarios: list) -> None:
    """The privileged teacher runs only where it can forecast the crowd (ScenarioError)."""
    if method == "teacher":
        from crowdsteer.learn.teacher import check_teacher_scenario

        for sc in scenarios:
            check_teacher_scenario(sc)


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from crowdsteer.evaluation.evaluate import evaluate, scenario_names
    from crowdsteer.evaluation.methods import parse_method
    from crowdsteer.learn.checkpoint import load_policy
    from crowdsteer.world.scenario import load_scenario

    if args.ablation == "oscillation":
        methods = _parse_list(args.methods or "crowdsteer-cpu-ppo,crowdsteer-no-osc", "methods")
        scenarios = _parse_list(args.scenarios or "empty,static-obstacle", "scenarios")
    else:
        methods = _parse_list(args.methods or "dwa,lidar,depth-cpu,crowdsteer-cpu", "methods")
        scenarios = _parse_list(
            args.scenarios or "narrow-static,narrow-ped,occluded-ped,dense-ped", "scenarios"
        )
    scenarios = expand_scenarios(scenarios)
    checkpoints = {}
    for item in args.checkpoint or []:
        if "=" not in item:
            raise InputError(f"--checkpoint takes METHOD=PATH, got '{item}'")
        m, path = item.split("=", 1)
        checkpoints[m] = path
    for m in checkpoints:
        if m not in methods:
            raise InputError(f"--checkpoint names '{m}', which is not one of --methods")
    # Validate everything before any episode runs or any file is written.
    names = scenario_names(scenarios)  # loads each; results are keyed by name (no two alike)
    for m in methods:
        choice = parse_method(m, checkpoints.get(m))
        if choice.kind == "policy":
            load_policy(choice.checkpoint, choice.architecture)
    if args.trajectories is not None and not Path(args.trajectories).is_file():
        raise ScenarioError(str(args.trajectories), "--trajectories", "no such file")
    for m in methods:
        _check_teacher(m, [load_scenario(s) for s in scenarios])
    out = Path(args.out)
    summary = evaluate(
        methods, scenarios, args.episodes, args.seed, out, args.workers, checkpoints,
        str(args.trajectories) if args.trajectories else None, args.resume, not args.no_replays,
        ablation=args.ablation, mcap_dir=args.mcap, world=args.world,
    )  # fmt: skip
    for m in methods:
        for s in names:
            c = summary[m][s]
            print(
                f"{m:>18} {s:<16} success {c['success_rate']['mean']:.2f} "
                f"collision {c['collision_rate']['mean']:.2f} "
                f"time {c['time_s']['mean']:.1f} s  path {c['path_length_m']['mean']:.2f} m"
            )
    if len(names) > 1:
        from crowdsteer.evaluation.evaluate import OVERALL

        by_cat = json.loads((out / "categories.json").read_text())
        for m in methods:
            c = by_cat[m][OVERALL]["success_rate"]
            lo, hi = c["ci95"]
            print(f"{m:>18} overall          success {c['mean']:.2f} [{lo:.2f}, {hi:.2f}] "
                  f"over {c['n']} episodes")  # fmt: skip
    print(f"wrote into {out}/:")
    for name, what in EVALUATE_OUTPUTS:
        if (out / name).exists():
            print(f"  {name:<16} {what}")
    if args.mcap:
        print(f"  and MCAP episodes into {args.mcap}/")
    return 0


EVALUATE_OUTPUTS = (
    ("summary.json", "method -> scenario -> metric: mean, 95% interval, n"),
    ("results.csv", "one row per robot-episode"),
    ("table1.md", "the paper's Table 1 metrics"),
    ("table2.md", "oscillations (the paper's Table 2)"),
    ("categories.md", "success per scene category and overall (also categories.json)"),
    ("plots/", "one trajectory plot per scenario (episode 0)"),
    ("replays/", "Meshcat HTML replays (episode 0 of each method x scenario)"),
    ("episodes/", "per-episode JSON records (what --resume reuses)"),
)


def _cmd_demo(args: argparse.Namespace) -> int:
    from crowdsteer.evaluation.episode import make_commander, make_controllers, run_episode
    from crowdsteer.evaluation.methods import sensors_for
    from crowdsteer.evaluation.viz import (
        decorate_replay,
        make_meshcat,
        plot_episode_panels,
        write_meshcat_html,
    )
    from crowdsteer.world.builder import build_world
    from crowdsteer.world.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    controllers = make_controllers(args.method, scenario, args.checkpoint)
    lidar, depth = sensors_for(controllers)
    meshcat = make_meshcat()
    if args.meshcat:
        print(f"Meshcat (localhost only): {meshcat.web_url()}")
    world = build_world(
        scenario, lidar=lidar, depth=depth, controllers=controllers or None, meshcat=meshcat
    )
    _check_teacher(args.method, [scenario])
    commander = make_commander(args.method, world)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    tag = (
        Path(args.method.split(":", 1)[1]).stem
        if args.method.startswith("policy:")
        else args.method
    )
    results, replays = [], []
    t_all = time.perf_counter()
    for k in range(args.episodes):
        seed = args.seed + k
        t0 = time.perf_counter()
        res = run_episode(world, seed, True, commander)
        decorate_replay(world, res)
        replays.append(write_meshcat_html(meshcat, out / f"{scenario.name}-{tag}-seed{seed}.html"))
        if k + 1 < args.episodes:  # the next episode's replay starts empty
            world.visualizer.DeleteRecording()
        results.append(res)
        mpd = res.min_pedestrian_distance_m()
        print(
            f"episode {k + 1}/{args.episodes} (seed {seed}): {res.outcome:<9} "
            f"time {res.time_s():5.1f} s  path {res.path_length_m():5.2f} m  "
            f"min distance to pedestrians {mpd:.2f} m  ({time.perf_counter() - t0:.1f} s wall)",
            flush=True,
        )
    png = plot_episode_panels(
        world.static_map,
        results,
        out / f"{scenario.name}-{tag}.png",
        f"{args.method} on {scenario.name}",
        labels=[f"episode {k + 1}, seed {r.seed}: {r.outcome}" for k, r in enumerate(results)],
    )
    wins = sum(r.outcome == "goal" for r in results)
    print(f"{wins}/{len(results)} reached the goal ({time.perf_counter() - t_all:.0f} s)")
    print("  Meshcat replays, one per episode (open in a browser):")
    for r, html in zip(results, replays, strict=True):
        print(f"    seed {r.seed} ({r.outcome}): {html}")
    print(f"  trajectories, one panel per episode: {png}")
    _wait_for_meshcat(args.meshcat, "the last episode")
    return 0


def _cmd_diagram(args: argparse.Namespace) -> int:
    from crowdsteer.evaluation.episode import make_controllers
    from crowdsteer.evaluation.methods import sensors_for
    from crowdsteer.world.builder import build_world
    from crowdsteer.world.diagram_plot import draw_diagram
    from crowdsteer.world.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    controllers = make_controllers(args.method, scenario, args.checkpoint)
    lidar, depth = sensors_for(controllers)
    world = build_world(scenario, lidar=lidar, depth=depth, controllers=controllers or None)
    path = draw_diagram(world.diagram, args.out, f"{scenario.name}: {args.method}", args.engine)
    print(f"wrote {path}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    if args.what == "train":
        from crowdsteer.bench.learn import bench_train, bench_train_compare

        if args.iterations < 1 or args.workers < 0 or args.batch < 1:
            raise InputError("--iterations and --batch must be >= 1, --workers >= 0")
        steps = args.steps or 2048
        if args.compare is not None:
            if args.world != "batched":
                raise InputError("--compare drake needs --world batched")
            out = bench_train_compare(
                args.method, args.iterations, steps, args.workers, args.critic, args.config,
                args.batch, args.repeats,
            )  # fmt: skip
        else:
            out = bench_train(args.method, args.iterations, steps, args.workers,
                              critic=args.critic, world=args.world, config=args.config,
                              batch=args.batch)  # fmt: skip
        _print(out, args.json)
        return 0
    if args.what == "soak":
        from crowdsteer.bench.soak import soak

        _print(soak(args.scenario, args.steps or 50_000, args.resets, args.seed), args.json)
        return 0
    if args.what == "policy":
        from crowdsteer.bench.learn import bench_policy

        if args.onnx is not None and not args.onnx.is_file():
            raise ScenarioError(str(args.onnx), "--onnx", "no such ONNX file")
        result = bench_policy(args.method, args.calls, args.threads, args.onnx, args.frames)
        _print(result, args.json)
        return 0
    if args.what == "parity":
        return _cmd_bench_parity(args)
    if args.what == "sim":
        from crowdsteer.bench.sim import bench_sim, bench_sim_batched

        if (args.steps is not None and args.steps < 1) or args.repeats < 1 or args.batch < 1:
            raise InputError("--steps, --repeats and --batch must be >= 1")
        if args.compare is not None and args.world != "batched":
            raise InputError("--compare drake needs --world batched")
        if args.world == "batched":
            out = bench_sim_batched(args.scenario, args.batch, args.steps or 100, args.repeats,
                                    args.seed, compare=args.compare == "drake")  # fmt: skip
        else:
            out = bench_sim(args.scenario, args.steps or 300, args.repeats, args.seed)
        if args.json:
            print(json.dumps(out))
        else:
            for k, v in out.items():
                print(f"{k:>24}: {v}")
        return 0
    raise SystemExit(f"unknown benchmark {args.what}")


def _cmd_bench_parity(args: argparse.Namespace) -> int:
    from crowdsteer.bench.parity import event_parity, save_worst, state_parity, summarize

    names = expand_scenarios(_parse_list(args.scenarios or "dense-ped", "scenarios"))
    if args.states < 1 or args.episodes < 0:
        raise InputError("--states must be >= 1 and --episodes >= 0")
    drivers = _parse_list(args.drivers, "drivers")
    for d in drivers:
        if d not in ("script", "dwa"):
            raise InputError(f"--drivers: unknown driver '{d}' (script, dwa)")
    rows, events, worst = [], [], None
    for name in names:
        res = state_parity(name, args.states, args.seed)
        rows += res["rows"]
        if worst is None or res["worst"][0] < worst[0]:
            worst = res["worst"]
        for d in drivers:
            if args.episodes:
                events.append(event_parity(name, range(args.seed, args.seed + args.episodes), d))
    out = summarize(rows, events) | {"scenarios": names, "seed": args.seed}
    out["events"] = [{k: e[k] for k in ("scenario", "driver", "episodes", "equal")} for e in events]
    out["worst_image"] = str(save_worst(worst, Path(args.out) / "parity-worst-state.png"))
    _print(out, args.json)
    return 0


def _add_method_arguments(s: argparse.ArgumentParser) -> None:
    """``--method`` (default the shipped policy) and ``--checkpoint`` for a learned one."""
    s.add_argument("--method", default="crowdsteer-cpu")
    s.add_argument("--checkpoint", help="checkpoint for a learned --method (default models/)")


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="crowdsteer", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("scenarios", help="list the shipped scenarios")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_scenarios)

    s = sub.add_parser("simulate", help="run one episode headless")
    s.add_argument("scenario", help="shipped scenario name or path to a scenario YAML file")
    s.add_argument("--seed", type=SEED, default=0)
    s.add_argument(
        "--controller",
        default="goal",
        help="goal, dwa, a learned method (crowdsteer-cpu, depth-cpu, ...), policy:CHECKPOINT",
    )
    s.add_argument("--checkpoint", help="checkpoint for a learned --controller (default models/)")
    s.add_argument("--html", type=Path, help="write a self-contained Meshcat HTML replay")
    s.add_argument("--mcap", type=Path, help="write the episode as MCAP (ROS 2 messages)")
    s.add_argument("--plot", type=Path, help="write a top-down trajectory PNG")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument(
        "--trajectories",
        type=Path,
        help="ETH/UCY-format file for the recorded-crowd scene (replay)",
    )
    s.add_argument("--meshcat", action="store_true", help="serve a live view on localhost")
    s.set_defaults(func=_cmd_simulate)

    s = sub.add_parser("train", help="PPO training through a config's curriculum stages")
    s.add_argument("--config", required=True, help="config file or shipped config name")
    s.add_argument("--out", help="run folder (checkpoints, tensorboard, curve); required")
    s.add_argument("--resume", action="store_true", help="continue the run in --out")
    s.add_argument("--show-config", action="store_true",
                   help="print the config as it would train (its bases merged, every default "
                        "filled in) and exit")  # fmt: skip
    s.add_argument("--workers", type=int_at_least(0),
                   help="rollout processes, 0: in this process (overrides config)")  # fmt: skip
    s.add_argument("--backend", choices=["local", "serial", "ray"], help="where workers run")
    s.add_argument("--ray-address", help="Ray cluster address (default: start a local one)")
    s.add_argument("--seed", type=SEED, help="overrides the config's seed")
    s.add_argument(
        "--stop-after", type=COUNT, help="stop (checkpointed) after N iterations; --resume later"
    )
    s.add_argument("--device", default="cpu",
                   help="the networks' device: cpu (default), cuda, cuda:N, mps (the PPO update "
                        "and batched rollouts' networks; the worlds stay on the CPU)")  # fmt: skip
    s.set_defaults(func=_cmd_train)

    s = sub.add_parser("pack", help="a run's resumable state in under 3 MB, for committing")
    s.add_argument("--out", required=True, type=Path, help="the run folder (has checkpoints/)")
    s.add_argument("--to", type=Path, help="folder for the pack and the tables (default --out)")
    s.set_defaults(func=_cmd_pack)

    s = sub.add_parser("demo", help="watch the shipped policy cross a dense crowd")
    s.add_argument("--scenario", default="dense-ped")
    _add_method_arguments(s)
    s.add_argument("--episodes", type=COUNT, default=3)
    s.add_argument("--seed", type=SEED, default=0)
    s.add_argument("--out", default="demo-output")
    s.add_argument("--meshcat", action="store_true", help="serve the live view on localhost")
    s.set_defaults(func=_cmd_demo)

    s = sub.add_parser("evaluate", help="methods x scenarios, same seeds; tables and plots")
    s.add_argument("--methods", help="comma-separated (default dwa,lidar,depth-cpu,crowdsteer-cpu)")
    s.add_argument("--scenarios", help="comma-separated (default the paper's four)")
    s.add_argument("--episodes", type=COUNT, default=30, help="episodes per method and scenario")
    s.add_argument("--seed", type=SEED, default=1000, help="episode k uses seed S + k")
    s.add_argument("--out", required=True, type=Path)
    s.add_argument("--workers", type=COUNT, default=2, help="parallel processes")
    s.add_argument("--checkpoint", action="append", help="METHOD=PATH (repeatable)")
    s.add_argument("--ablation", choices=["oscillation"], help="Table 2 defaults")
    s.add_argument("--trajectories", type=Path, help="ETH/UCY file for the replay scenario")
    s.add_argument("--resume", action="store_true", help="run only the missing episodes")
    s.add_argument("--no-replays", action="store_true", help="skip the Meshcat HTML replays")
    s.add_argument("--mcap", type=Path, help="also write every episode as MCAP into this folder")
    s.add_argument(
        "--world",
        choices=["drake", "batched"],
        default="drake",
        help="drake: the Diagram (tables, validation); batched: the training world",
    )
    s.set_defaults(func=_cmd_evaluate)

    add_deploy_commands(sub, _add_method_arguments)

    s = sub.add_parser("diagram", help="draw a scenario's Drake Diagram (SVG, PNG or .dot)")
    s.add_argument("scenario", help="shipped scenario name or path to a scenario YAML file")
    s.add_argument("--out", required=True, type=path_with_suffix(".svg", ".png", ".dot"),
                   help="FILE.svg, FILE.png or FILE.dot")  # fmt: skip
    s.add_argument("--engine", choices=["layered", "dot"], default="layered",
                   help="layered: the built-in layout; dot: Graphviz (if installed)")  # fmt: skip
    _add_method_arguments(s)
    s.set_defaults(func=_cmd_diagram)

    s = sub.add_parser("bench", help="speed benchmarks (JSON with --json)")
    s.add_argument("what", choices=["sim", "train", "policy", "soak", "parity"])
    s.add_argument("--world", choices=["drake", "batched"], default="drake", help="(sim)")
    s.add_argument("--compare", choices=["drake"], help="sim --world batched: A/B in one run")
    s.add_argument("--batch", type=COUNT, default=64, help="batched episodes (sim)")
    s.add_argument("--scenarios", help="parity: comma-separated scenarios (default dense-ped)")
    s.add_argument("--states", type=COUNT, default=10, help="parity: states per scenario")
    s.add_argument(
        "--episodes", type=int_at_least(0), default=20, help="parity: episodes per driver"
    )
    s.add_argument("--drivers", default="script,dwa", help="parity: episode drivers")
    s.add_argument("--out", default="parity-output", help="parity: where the worst image goes")
    s.add_argument("--resets", type=COUNT, default=2000, help="episode resets (soak)")
    s.add_argument("--method", default="crowdsteer-cpu", help="network (train, policy)")
    s.add_argument("--iterations", type=COUNT, default=3, help="measured iterations (train)")
    s.add_argument("--workers", type=int_at_least(0), default=2, help="rollout workers (train)")
    s.add_argument("--critic", choices=["sensors", "privileged"], help="critic (train)")
    s.add_argument("--config", help="train: take the PPO settings of this config")
    s.add_argument("--calls", type=COUNT, default=300, help="inference calls (policy)")
    s.add_argument("--threads", type=COUNT, default=2, help="torch/onnx threads (policy)")
    s.add_argument("--onnx", type=Path, help="time this ONNX file with onnxruntime (policy)")
    s.add_argument("--frames", type=int_at_least(1), default=3, help="frames per stack (policy)")
    s.add_argument("--scenario", default="dense-ped")
    s.add_argument(
        "--steps", type=COUNT, default=None, help="sim: steps (300); train: per iteration (2048)"
    )
    s.add_argument("--repeats", type=COUNT, default=3)
    s.add_argument("--seed", type=SEED, default=0)
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_bench)
    return p


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # a bad argument (one line printed, 2) or --help (0)
        return int(exc.code or 0)
    try:
        return args.func(args)
    except InputError as exc:  # bad input; anything else is a bug and keeps its traceback
        print(f"crowdsteer: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
