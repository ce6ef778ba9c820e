"""Frames: the calibration of one frame, cold or tracked from the previous one.

- ``cold``: :func:`~fivepoint_sports.frames.cold.calibrate_image`, detection, registration, the
  off-plane points and Chen's five-point solve;
- ``tracking``: :class:`~fivepoint_sports.frames.tracking.Tracker`, a clip's frames from one
  another, cold again after a cut;
- ``line_fit``: what a camera's line matches say (RMS, confirmed keypoints, error bars);
- ``confidence``: how likely a frame's camera is right, and when it is ``uncertain``;
- ``working_size``: the frame size the detector works at, and the mapping to and from it;
- ``result``: :class:`.FrameResult` and its picklable record, :class:`.FrameRecord`.
"""
