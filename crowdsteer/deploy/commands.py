"""The robot-facing ``crowdsteer`` commands: ``export`` (ONNX), ``drive-log`` (a policy over a
recorded bag or MCAP) and ``ros-bridge`` (a live robot through rosbridge). ``crowdsteer.cli``
registers them with :func:`add_deploy_commands`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from crowdsteer.cli_args import float_above
from crowdsteer.errors import InputError


def _cmd_export(args: argparse.Namespace) -> int:
    from crowdsteer.deploy.export import export_onnx
    from crowdsteer.evaluation.methods import parse_method

    choice = parse_method(args.method, args.checkpoint)
    path = export_onnx(choice.checkpoint, args.onnx, choice.architecture)
    print(f"wrote {path}")
    return 0


def _goal_arg(text: str) -> list[float]:
    try:
        goal = [float(x) for x in text.split(",")]
    except ValueError:
        goal = []
    if len(goal) != 2:
        raise InputError(f"--goal takes X,Y in metres (the odometry frame): {text!r}")
    return goal


def _robot_inputs(args: argparse.Namespace, command: str):
    """The goal (X,Y) and the learned policy a robot-facing command runs."""
    from crowdsteer.evaluation.methods import parse_method
    from crowdsteer.learn.checkpoint import load_policy

    goal = _goal_arg(args.goal) if args.goal is not None else None
    choice = parse_method(args.method, args.checkpoint)
    if choice.kind != "policy":
        raise InputError(f"--method {args.method}: {command} runs a learned policy")
    return goal, load_policy(choice.checkpoint, choice.architecture)


def _cmd_ros_bridge(args: argparse.Namespace) -> int:
    from crowdsteer.deploy.ros_bridge import run_bridge

    goal, model = _robot_inputs(args, "ros-bridge")
    if goal is None:
        raise InputError("--goal X,Y is required for a live robot")
    topics = {"scan": args.scan, "depth": args.depth, "odom": args.odom}
    counts = run_bridge(args.url, topics, goal, model, cmd_topic=args.cmd_vel,
                        dry_run=args.dry_run, duration_s=args.duration)  # fmt: skip
    print(
        f"stopped: {counts['ticks']} control steps, {counts['sent']} commands sent, "
        f"{counts['stale_ticks']} steps held at zero by the watchdog"
    )
    return 0


def _cmd_drive_log(args: argparse.Namespace) -> int:
    from crowdsteer.deploy.drive_log import drive, log_goal, write_outputs

    goal, model = _robot_inputs(args, "drive-log")
    if goal is None:  # the goal the log recorded (simulate --mcap writes /goal)
        goal = log_goal(args.log, args.goal_topic)
    rows = drive(args.log, args.scan, args.depth, args.odom, goal, model, dt_s=args.dt)
    files = write_outputs(rows, args.out, goal, f"{args.log.name}: {args.method}")
    print(f"{len(rows)} control steps; wrote {files['csv']}, {files['plot']}")
    return 0


def _add_robot_arguments(
    s: argparse.ArgumentParser, add_method_arguments: Callable[[argparse.ArgumentParser], None]
) -> None:
    """The topics, goal and policy of the robot-facing commands (drive-log, ros-bridge)."""
    s.add_argument("--scan", help="sensor_msgs/LaserScan topic")
    s.add_argument("--depth", help="depth sensor_msgs/Image topic (32FC1 m or 16UC1 mm)")
    s.add_argument("--odom", required=True, help="nav_msgs/Odometry topic")
    s.add_argument("--goal", help="X,Y of the goal in the odometry frame (m)")
    add_method_arguments(s)


def add_deploy_commands(
    sub: argparse._SubParsersAction,
    add_method_arguments: Callable[[argparse.ArgumentParser], None],
) -> None:
    """Register export, drive-log and ros-bridge on the ``crowdsteer`` command's subparsers;
    ``add_method_arguments`` adds the shared ``--method`` / ``--checkpoint`` pair."""
    s = sub.add_parser("export", help="write a policy's mean-action network as ONNX")
    add_method_arguments(s)
    s.add_argument("--onnx", required=True, type=Path)
    s.set_defaults(func=_cmd_export)

    s = sub.add_parser("drive-log", help="run a policy over a recorded robot log (bag or MCAP)")
    s.add_argument("log", type=Path, help="ROS 1 bag, ROS 2 bag folder or MCAP file")
    _add_robot_arguments(s, add_method_arguments)
    s.add_argument("--goal-topic", default="/goal",
                   help="MarkerArray topic holding the goal, used without --goal")  # fmt: skip
    s.add_argument("--dt", type=float_above(0.0), default=0.1, help="control period (s)")
    s.add_argument("--out", required=True, type=Path)
    s.set_defaults(func=_cmd_drive_log)

    s = sub.add_parser("ros-bridge", help="drive a live robot through rosbridge (ROS 1 or 2)")
    s.add_argument("--url", required=True, help="rosbridge websocket, ws://HOST:9090")
    _add_robot_arguments(s, add_method_arguments)
    s.add_argument("--cmd-vel", default="/cmd_vel", help="geometry_msgs/Twist topic to publish")
    s.add_argument("--dry-run", action="store_true", help="compute and log, publish nothing")
    s.add_argument("--duration", type=float_above(0.0), help="stop after this many seconds")
    s.set_defaults(func=_cmd_ros_bridge)
