"""Outputs of a run, each a sink of its records (``write(record, image=None)``) where it is one.

- ``camera_csv``: the camera CSV of CONVENTIONS.md, which owns every column;
- ``recording``: the rerun recording (``--rrd``), and ``viewer`` the local viewer it may start;
- ``construction``: Chen's construction on the ground (G', P0, P1, L2, Pe, E', L3) from a camera;
- ``debug_sheet``: the debug sheet of a frame (``--debug-dir``);
- ``court_diagram``: a court's labelled bird's-eye diagram (``fivepoint courts --image``);
- ``points``: points through a camera CSV's cameras, pixels to court metres and back
  (``fivepoint project``);
- ``export``: a camera CSV's cameras as OpenCV, COLMAP and SoccerNet files, and back
  (``fivepoint export``).
"""
