"""``python -m shaderlab``: the same as the ``shaderlab`` command."""

from __future__ import annotations

import sys

from shaderlab.cli import main

sys.exit(main())
