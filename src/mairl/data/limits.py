"""Resource limits checked before work starts: a job whose tables would not fit in memory
is refused at once, with the size it would need, instead of failing (or swapping) after
minutes of work.

:func:`available_memory` is what the operating system says this process could still use
(``MemAvailable`` on Linux, else the physical memory), lowered by an address-space limit
(``ulimit -v``) when one is set; :func:`check_memory` compares an estimate with it.
Estimates are of the dominant arrays only, so a refusal is certain to be right, while
a job just under the limit may still run short.
"""

from __future__ import annotations

import os

from mairl.errors import ValidationError


def format_bytes(n: float) -> str:
    """``123456789`` -> ``'117.7 MiB'``."""
    value = float(n)
    for unit in ("bytes", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if value < 1024 or unit == "PiB":
            return f"{value:.0f} {unit}" if unit == "bytes" else f"{value:.1f} {unit}"
        value /= 1024
    return f"{value:.1f} PiB"  # pragma: no cover - the loop returns


def _meminfo_available() -> int | None:
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def available_memory() -> int | None:
    """Bytes of memory this process may still allocate, or None when unknown."""
    found = _meminfo_available()
    if found is None:
        try:
            found = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        except (AttributeError, ValueError, OSError):
            found = None
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
        if soft not in (resource.RLIM_INFINITY, -1) and soft > 0:
            found = soft if found is None else min(found, soft)
    except (ImportError, AttributeError, ValueError, OSError):  # pragma: no cover - Windows
        pass
    return found


def check_memory(nbytes: float, what: str, *, detail: str = "") -> None:
    """Raise ``ValidationError`` when ``nbytes`` (an estimate of what ``what`` needs) is
    more than :func:`available_memory`; the message gives both sizes."""
    available = available_memory()
    if available is None or nbytes <= available:
        return
    why = f" ({detail})" if detail else ""
    raise ValidationError(
        f"{what} needs about {format_bytes(nbytes)} of memory{why}, but only "
        f"{format_bytes(available)} are available; make it smaller"
    )
