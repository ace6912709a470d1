"""Compiling the chapter's generated and hand-written C into shared libraries (a leaf module: both
``system`` and ``equilibrium`` use it, so neither imports the other for it)."""
from __future__ import annotations

import os


def compile_c(src: str, tag: str):
    """Compile C source into a shared library once (cached by source hash in the temp dir)."""
    import ctypes
    import hashlib
    import shutil
    import subprocess
    import tempfile
    from pathlib import Path

    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        return None
    digest = hashlib.sha1(src.encode()).hexdigest()[:16]
    cache = Path(tempfile.gettempdir()) / "pacman_lab_soft_rrt"
    cache.mkdir(exist_ok=True)
    so = cache / f"{tag}_{digest}.so"
    if not so.exists():
        c = cache / f"{tag}_{digest}_{os.getpid()}.c"
        c.write_text(src)
        tmp_so = cache / f"{tag}_{digest}_{os.getpid()}.so"
        r = subprocess.run([cc, "-O2", "-shared", "-fPIC", str(c), "-o", str(tmp_so), "-lm"],
                           capture_output=True, text=True)
        c.unlink()
        if r.returncode != 0:
            return None
        os.replace(tmp_so, so)
    return ctypes.CDLL(str(so))
