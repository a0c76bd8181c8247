"""The suite's fixtures and helpers live in the ``helpers`` package (tests/helpers/); this only
loads its pytest plugin, so a run from any folder gets them."""

pytest_plugins = ["helpers.plugin"]
