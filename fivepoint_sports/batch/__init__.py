"""Batches: the inputs a user names, the plan of a run and the run itself.

- ``sources``: frames from image files, folders of images, globs and videos;
- ``plan``: a run as chunks (one video's frames, or consecutive images of a folder), each
  calibrated on its own so that any split gives the same rows;
- ``run``: the frames of a chunk calibrated in order (tracked within a clip), and the one run
  loop, :func:`~fivepoint_sports.batch.run.run_batch`, that feeds every output in plan order;
- ``parallel``: chunks in local processes or on a Dask cluster.
"""
