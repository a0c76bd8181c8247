"""Write src/shaderlab/scenes/scene.schema.json from the scene loader's key tables.

Run ``.venv/bin/python tools/make_schema.py`` after adding a scene-file key; tests/test_schema.py
fails while the shipped file and the loader disagree.
"""

from __future__ import annotations

from shaderlab.scene._schema import schema_path, schema_text

if __name__ == "__main__":
    path = schema_path()
    path.write_text(schema_text(), encoding="utf-8", newline="\n")
    print(f"wrote {path}")
