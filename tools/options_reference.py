"""Write docs/options.md from the option schema (``make docs``)."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT.parent))

from pathglide.core.files import write_text_atomic  # noqa: E402
from pathglide.core.requests.reference import reference  # noqa: E402

if __name__ == "__main__":
    target = ROOT / "docs" / "options.md"
    write_text_atomic(target, reference())
    print(f"wrote {target.relative_to(ROOT)}")
