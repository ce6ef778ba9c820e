"""``python -m fivepoint_sports.synth [FOLDER | --benchmark]``: write the shipped samples into
FOLDER (``samples``), or measure the renderer's frame rate per sport."""

from .clip import main

raise SystemExit(main())
