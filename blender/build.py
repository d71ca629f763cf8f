"""Build dist/footfall_blender.zip: the Blender extension, footfall's core vendored inside it.

Usage: python blender/build.py [OUT.zip]. The zip's root holds blender_manifest.toml and the
add-on's modules (Blender's extension layout); footfall/ inside it is src/footfall without the
command line, the plots and the C speedups (numpy only; their absence changes no result).
"""

from __future__ import annotations

import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ADDON = ROOT / "blender" / "footfall_blender"
CORE = ROOT / "src" / "footfall"
LEFT_OUT = {"cli.py", "plot.py", "view.py", "evaluate.py"}  # typer, matplotlib, the HTML viewer, scoring


def build(target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as archive:
        for path in sorted(ADDON.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                archive.write(path, path.relative_to(ADDON).as_posix())
        for path in sorted(CORE.rglob("*.py")):
            if path.name in LEFT_OUT or "__pycache__" in path.parts:
                continue
            archive.write(path, ("footfall" / path.relative_to(CORE)).as_posix())
    return target


if __name__ == "__main__":
    out = build(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "dist" / "footfall_blender.zip")
    print(f"wrote {out} ({out.stat().st_size // 1024} kB)")
