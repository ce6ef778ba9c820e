"""Detection: what a frame shows of a court, before any model is fitted.

- ``pixels``: grey levels and mask helpers shared by the detectors;
- ``surface``: the playing surface from its colour;
- ``ridge``: court-line pixels (Hessian ridges on the surface), :class:`.LineEvidence`;
- ``lines``: straight lines fitted to them;
- ``vanishing``: the lines grouped into the court's two directions;
- ``ellipses``: the court's circles;
- ``references``: the off-plane points (post tops, net corners, backboard corners), measured
  where a camera predicts them.
"""
