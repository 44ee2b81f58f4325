"""A rosbridge-protocol server for the tests (no ROS): answers advertise / subscribe / publish /
unsubscribe / unadvertise over a websocket, feeds canned sensor messages at 20 Hz for
``feed_s`` seconds to whoever subscribed, and appends every message published to it as one JSON
line to ``out``. Prints ``PORT <n>`` once listening. Usage: python rosbridge_stub.py OUT FEED_S
"""

from __future__ import annotations

import asyncio
import base64
import json
import sys
import time

import numpy as np
from autobahn.asyncio.websocket import WebSocketServerFactory, WebSocketServerProtocol

OUT, FEED_S = sys.argv[1], float(sys.argv[2])
T0 = None  # the first subscription: feeding lasts FEED_S from then


def header(frame):
    t = time.time()
    return {"stamp": {"sec": int(t), "nanosec": int((t % 1) * 1e9)}, "frame_id": frame}


def canned(topic_type):
    if topic_type == "sensor_msgs/LaserScan":  # a 270 deg scanner in an empty room
        return {
            "header": header("laser"),
            "angle_min": -2.356194,
            "angle_max": 2.356194,
            "angle_increment": float(np.deg2rad(0.375)),
            "time_increment": 0.0,
            "scan_time": 0.05,
            "range_min": 0.05,
            "range_max": 30.0,
            "ranges": [10.0] * 721,
            "intensities": [],
        }
    if topic_type == "sensor_msgs/Image":
        data = np.full((120, 150), 5.0, "<f4").tobytes()
        return {
            "header": header("camera_depth_optical_frame"),
            "height": 120,
            "width": 150,
            "encoding": "32FC1",
            "is_bigendian": 0,
            "step": 600,
            "data": base64.b64encode(data).decode(),
        }
    zero = {"x": 0.0, "y": 0.0, "z": 0.0}
    return {
        "header": header("odom"),
        "child_frame_id": "base_link",
        "pose": {
            "pose": {"position": zero, "orientation": {**zero, "w": 1.0}},
            "covariance": [0.0] * 36,
        },
        "twist": {"twist": {"linear": zero, "angular": zero}, "covariance": [0.0] * 36},
    }


class Bridge(WebSocketServerProtocol):
    def onOpen(self):
        self.subs = {}
        self.task = asyncio.get_event_loop().create_task(self.feed())

    async def feed(self):
        while True:
            if T0 is not None and time.monotonic() - T0 < FEED_S:
                for topic, kind in list(self.subs.items()):
                    msg = {"op": "publish", "topic": topic, "msg": canned(kind)}
                    self.sendMessage(json.dumps(msg).encode())
            await asyncio.sleep(0.05)

    def onMessage(self, payload, is_binary):
        global T0
        m = json.loads(payload)
        if m.get("op") == "subscribe":
            T0 = T0 if T0 is not None else time.monotonic()
            self.subs[m["topic"]] = m.get("type", "")
        elif m.get("op") == "unsubscribe":
            self.subs.pop(m["topic"], None)
        elif m.get("op") == "publish":
            with open(OUT, "a") as f:
                f.write(
                    json.dumps(
                        {"t": time.monotonic() - (T0 or 0.0), "topic": m["topic"], "msg": m["msg"]}
                    )
                    + "\n"
                )

    def onClose(self, was_clean, code, reason):
        if hasattr(self, "task"):
            self.task.cancel()


async def main():
    factory = WebSocketServerFactory()
    factory.protocol = Bridge
    server = await asyncio.get_event_loop().create_server(factory, "127.0.0.1", 0)
    print("PORT", server.sockets[0].getsockname()[1], flush=True)
    await asyncio.sleep(3600)


asyncio.run(main())
