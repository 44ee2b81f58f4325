"""Towards real robots: ONNX export, MCAP logs with ROS 2 messages, recorded robot logs driven
through a policy offline, and a rosbridge client for a live robot."""
