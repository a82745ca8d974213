"""Pin a requirement with an extra beside its plain pin in environment.lock.

`uv pip compile` writes one entry per package (`urllib3==2.8.0`), but pip's hash-checking
install also resolves a requirement with an extra (selenium asks for `urllib3[socks]`) as a
requirement of its own, and refuses it unless it is pinned too. This copies the plain entry,
with its hashes, under the name with the extra. Run by `make lock`:

    python tools/pin_extras.py environment.lock 'urllib3[socks]'
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

NOTE = (
    "# {name} twice, plain and with the [{extra}] extra: pip's hash-checking mode needs the\n"
    "# extra pinned too (it resolves {name}[{extra}] as its own requirement).\n"
    "# Added by tools/pin_extras.py (make lock).\n"
)


def pin_extra(lock: str, requirement: str) -> str:
    """Return `lock` with `requirement` (`name[extra]`) pinned like its plain entry."""
    match = re.fullmatch(r"([A-Za-z0-9_.-]+)\[([A-Za-z0-9_.-]+)\]", requirement)
    if match is None:
        raise ValueError(f"{requirement!r}: expected name[extra], e.g. urllib3[socks]")
    name, extra = match.groups()
    if re.search(rf"^{re.escape(requirement)}==", lock, flags=re.MULTILINE):
        return lock
    block = re.search(
        rf"^{re.escape(name)}==\S+ \\\n(?:    .*\n)*", lock, flags=re.MULTILINE | re.IGNORECASE
    )
    if block is None:
        raise ValueError(f"{name} is not pinned in the lock file; cannot pin {requirement}")
    text = block.group(0)
    copy = requirement + text[len(name) :]
    note = NOTE.format(name=name, extra=extra)
    return lock[: block.start()] + note + text + copy + lock[block.end() :]


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    path = Path(argv[1])
    lock = path.read_text()
    for requirement in argv[2:]:
        lock = pin_extra(lock, requirement)
    path.write_text(lock)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
