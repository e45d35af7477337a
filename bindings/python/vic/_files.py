"""Output file modes: vic writes its outputs through a temporary (mkstemp, mkdtemp: mode 0600 / 0700)
renamed into place, and gives them the mode a plain open() or mkdir() would, under the umask."""
from __future__ import annotations

import os


def _umask() -> int:
    try:  # Linux: read it without changing it (os.umask would, for a moment, in every thread)
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def give_default_mode(path: "os.PathLike[str] | str", directory: bool = False) -> None:
    """chmod path to 0666 (a file) or 0777 (a folder) less the umask."""
    os.chmod(path, (0o777 if directory else 0o666) & ~_umask())
