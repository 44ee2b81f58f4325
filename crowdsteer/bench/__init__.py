"""Benchmarks with JSON output: simulation speed (``sim.py``), training throughput and policy
latency (``learn.py``), and the memory soak (``soak.py``)."""
