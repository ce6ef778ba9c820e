"""The lab: measuring the tool, not running it.

- ``evaluation``: IoU_part, IoU_whole, keypoint and camera errors (the benchmarks use them);
- ``paper_simulation``: Chen (2016), Sec. VII-A, the five-point method under noise
  (``fivepoint simulate``).
"""
