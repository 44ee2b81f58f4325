"""Evaluation and baselines: episodes and their events, metrics with CIs, the method registry,
the DWA baseline's planning and scoring (``dwa.py``), feasibility and LPS bounds, Table 1/2
(``evaluate.py``) and pictures (``viz.py``)."""
