"""The court models shipped with fivepoint-sports (one YAML file each).

This folder is installed as the package ``fivepoint_sports.courts.bundled``, so that a wheel
carries it; ``fivepoint_sports.load_court`` reads it with ``importlib.resources``. To make a
court of your own, copy one of these files and pass its path wherever a court name goes.
"""
