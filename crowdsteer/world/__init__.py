"""The simulated world: scenario files and their validation, the Drake Diagram builder
(``builder.py``), procedural scenes (``procgen.py``), robot profiles, pedestrian dynamics and
recorded crowds, and the planar geometry the lidar's ray casting rests on (``geometry.py``)."""
