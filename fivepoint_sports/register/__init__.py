"""Registration: which image lines are which court lines, and the camera they give.

- ``model``: the court's lines as the search samples them;
- ``hypotheses``: cameras from line (and circle) correspondences, pruned by what a broadcast
  camera can be;
- ``scoring``: how well a hypothesis explains the line pixels;
- ``matching``: model samples matched along their normals and the camera refined on them
  (shared with the tracker);
- ``search``: :func:`~fivepoint_sports.register.search.register_court`, the guided search
  that puts these together.
"""
