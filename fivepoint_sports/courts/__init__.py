"""Court models: the rulebook geometry of each sport, loaded from YAML.

- ``model``: :class:`~fivepoint_sports.courts.model.Court`, its painted lines, named points and
  off-plane reference objects;
- ``loader``: :func:`~fivepoint_sports.courts.loader.load_court` reads a court YAML (a shipped
  one by name, or any path) and says what is wrong with a malformed one;
- ``expressions``: the safe arithmetic of court files;
- ``bundled``: the shipped YAMLs (the repository's top-level ``courts/`` folder, installed here).
"""
