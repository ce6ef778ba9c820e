"""Synthetic broadcasts with ground truth: the renderer the tests and benchmarks use.

- ``venue``: what surrounds each sport's court, and where its cameras may stand;
- ``camera_paths``: the broadcast cameras, their operators and the cuts between them;
- ``textures``: the ground, boards, crowd and nets as textures;
- ``people``: players and officials, their movement and figures;
- ``raster``: clipping and polygon helpers;
- ``renderer``: :class:`~fivepoint_sports.synth.renderer.Renderer`, one frame and its truth;
- ``clip``: :func:`~fivepoint_sports.synth.clip.render_clip` (``fivepoint render``) and the
  shipped samples (``python -m fivepoint_sports.synth``).
"""
