"""Solvers: cameras from correspondences.

- ``five_point``: Chen's closed form from four ground points and one off the ground, one frame
  or a batch of frames;
- ``from_points``: any set of correspondences, the best-conditioned closed form refined;
- ``refine``: bundle adjustment and the fit to line pixels, on ``lm``, the one
  Levenberg-Marquardt loop;
- ``covariance``: error bars of a refined camera.
"""
