"""``python -m fivepoint_sports.cli``: the ``fivepoint`` command."""

from .app import main

main()
