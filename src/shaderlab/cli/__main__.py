"""``python -m shaderlab.cli``: the same as ``shaderlab``."""

from __future__ import annotations

import sys

from shaderlab.cli import main

sys.exit(main())
